find_package(nlohmann_json REQUIRED)

# Math is built optimised even in Debug builds: Eigen at -O0 is far too slow to test.
sparsebody_library(sparsebody_model STATIC model_file.cpp layers.cpp networks.cpp body_model.cpp body_stream.cpp
  ik_baseline.cpp model_catalog.cpp)
# Where an installed tree keeps the weights, from its binaries and from libsparsebody (a
# multiarch libdir, lib/x86_64-linux-gnu, is two levels deep).
include(GNUInstallDirs)
file(RELATIVE_PATH SPARSEBODY_BIN_TO_WEIGHTS "/prefix/${CMAKE_INSTALL_BINDIR}"
  "/prefix/${CMAKE_INSTALL_DATADIR}/sparsebody/weights")
file(RELATIVE_PATH SPARSEBODY_LIB_TO_WEIGHTS "/prefix/${CMAKE_INSTALL_LIBDIR}"
  "/prefix/${CMAKE_INSTALL_DATADIR}/sparsebody/weights")
target_compile_definitions(sparsebody_model PRIVATE
  SPARSEBODY_DEFAULT_MODEL_DIR="${PROJECT_SOURCE_DIR}/model/weights"
  SPARSEBODY_BIN_TO_WEIGHTS="${SPARSEBODY_BIN_TO_WEIGHTS}"
  SPARSEBODY_LIB_TO_WEIGHTS="${SPARSEBODY_LIB_TO_WEIGHTS}")
target_compile_options(sparsebody_model PRIVATE $<$<CONFIG:Debug>:-O2>)
target_link_libraries(sparsebody_model PUBLIC sparsebody_pipeline sparsebody_core
  PRIVATE nlohmann_json::nlohmann_json)

# The shipped weights, where model_catalog looks for them next to an installed binary.
install(FILES weights/sparsebody.safetensors weights/lstm.safetensors
  weights/avatarposer.safetensors DESTINATION ${CMAKE_INSTALL_DATADIR}/sparsebody/weights)
