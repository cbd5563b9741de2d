find_package(nlohmann_json REQUIRED)

# Math is built optimised even in Debug builds: Eigen at -O0 is far too slow to test.
sparsebody_library(sparsebody_model STATIC model_file.cpp layers.cpp networks.cpp body_model.cpp body_stream.cpp
  ik_baseline.cpp)
target_compile_options(sparsebody_model PRIVATE $<$<CONFIG:Debug>:-O2>)
target_link_libraries(sparsebody_model PUBLIC sparsebody_pipeline sparsebody_core
  PRIVATE nlohmann_json::nlohmann_json)
