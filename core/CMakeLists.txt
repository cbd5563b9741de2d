sparsebody_library(sparsebody_core STATIC
  time.cpp rotation.cpp skeleton.cpp forward_kinematics.cpp device_sample.cpp safetensors.cpp
  text_file.cpp unity_frame.cpp osc_reader.cpp tcp_listener.cpp ip_address.cpp)
find_package(nlohmann_json REQUIRED)
# Boost (header-only in Debian): Asio and Beast for the small TCP/HTTP servers
# (tcp_listener, http_connection) that the OSCQuery service and the web viewer share.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(sparsebody_core PUBLIC Eigen3::Eigen Boost::headers
  PRIVATE nlohmann_json::nlohmann_json)
