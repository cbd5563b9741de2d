add_executable(sparsebody
  main.cpp command.cpp sim_command.cpp convert_command.cpp demo_command.cpp
  skeletons_command.cpp)
target_include_directories(sparsebody PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sparsebody PRIVATE sparsebody_sim CLI11::CLI11 sparsebody_warnings)
