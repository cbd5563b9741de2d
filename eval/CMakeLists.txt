find_package(nlohmann_json REQUIRED)

sparsebody_library(sparsebody_eval STATIC eval_clip.cpp metrics.cpp evaluate.cpp)
target_link_libraries(sparsebody_eval PUBLIC sparsebody_tracker sparsebody_mocap
  sparsebody_drv_simulated PRIVATE nlohmann_json::nlohmann_json)
