add_executable(sparsebody
  main.cpp command.cpp sim_command.cpp convert_command.cpp demo_command.cpp
  skeletons_command.cpp
  features_command.cpp calibrate_command.cpp dataset_command.cpp
  model_info_command.cpp eval_command.cpp bench_command.cpp
  replay_command.cpp replay_input.cpp view_command.cpp status_command.cpp decode_command.cpp
  record_command.cpp devices_command.cpp)
target_include_directories(sparsebody PRIVATE ${PROJECT_SOURCE_DIR})
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
target_link_libraries(sparsebody PRIVATE sparsebody_mocap sparsebody_drv_simulated
  sparsebody_drv_device_log sparsebody_tracker sparsebody_dataset sparsebody_eval sparsebody_daemon sparsebody_viewer
  nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11 sparsebody_version sparsebody_warnings)
target_compile_definitions(sparsebody PRIVATE SPARSEBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GNUInstallDirs)
install(TARGETS sparsebody RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
