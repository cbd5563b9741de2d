# The streaming seam: device samples in, body poses out (pipeline + model), and the
# offline replay of finite sources through it.
sparsebody_library(sparsebody_tracker STATIC body_tracker.cpp offline_replay.cpp)
target_link_libraries(sparsebody_tracker PUBLIC sparsebody_model sparsebody_pipeline
  sparsebody_drivers)
