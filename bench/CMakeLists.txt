find_package(benchmark REQUIRED)

add_executable(sim_bench sim_bench.cpp)
target_include_directories(sim_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_bench PRIVATE sparsebody_mocap sparsebody_drv_simulated
  benchmark::benchmark_main sparsebody_warnings)

add_executable(pipeline_bench pipeline_bench.cpp)
target_include_directories(pipeline_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(pipeline_bench PRIVATE sparsebody_tracker sparsebody_mocap
  sparsebody_drv_simulated benchmark::benchmark_main sparsebody_warnings)

add_executable(model_bench model_bench.cpp)
target_include_directories(model_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(model_bench PRIVATE sparsebody_model benchmark::benchmark_main
  sparsebody_warnings)
target_compile_definitions(model_bench PRIVATE SPARSEBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The daemon's targets: sample in to datagram out through loopback, replay speed, memory.
add_executable(daemon_bench daemon_bench.cpp)
target_include_directories(daemon_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(daemon_bench PRIVATE sparsebody_daemon sparsebody_warnings)
