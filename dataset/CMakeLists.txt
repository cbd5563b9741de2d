find_package(nlohmann_json REQUIRED)

sparsebody_library(sparsebody_dataset STATIC dataset_export.cpp take_simulation.cpp)
target_link_libraries(sparsebody_dataset PUBLIC sparsebody_sim sparsebody_pipeline
  PRIVATE nlohmann_json::nlohmann_json)
