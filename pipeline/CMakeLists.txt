find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)

sparsebody_library(sparsebody_pipeline STATIC
  aligner.cpp features.cpp input_stats.cpp calibration.cpp)
target_link_libraries(sparsebody_pipeline PUBLIC sparsebody_core
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus)
