# libsparsebody: the API other programs build on (sparsebody/*.hpp: models, trackers,
# samples, bodies, device logs, offline replay), as one shared library. Its headers use the
# standard library only (C++17); each stage's static library is linked in and hidden
# (-fvisibility=hidden here, --exclude-libs for the archives), so the library exports the
# sparsebody::api names and nothing else (tests/api/exported_symbols_test.sh checks it).
add_library(sparsebody_lib SHARED
  convert.cpp names.cpp model.cpp tracker.cpp device_log.cpp replay.cpp version.cpp)
add_library(sparsebody::sparsebody ALIAS sparsebody_lib)
target_sources(sparsebody_lib PUBLIC FILE_SET HEADERS BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_BINARY_DIR}/generated FILES
  sparsebody/sparsebody.hpp sparsebody/export.hpp sparsebody/result.hpp sparsebody/geometry.hpp
  sparsebody/sample.hpp sparsebody/body.hpp sparsebody/model.hpp sparsebody/tracker.hpp
  sparsebody/device_log.hpp sparsebody/replay.hpp
  ${PROJECT_BINARY_DIR}/generated/sparsebody/version.hpp)
target_compile_features(sparsebody_lib PUBLIC cxx_std_17)
target_include_directories(sparsebody_lib PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sparsebody_lib PRIVATE sparsebody_tracker sparsebody_drv_device_log
  sparsebody_warnings)
set_target_properties(sparsebody_lib PROPERTIES
  OUTPUT_NAME sparsebody
  EXPORT_NAME sparsebody
  VERSION ${PROJECT_VERSION}
  # 0.x: each minor version may break the ABI (sparsebody/version.hpp).
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_options(sparsebody_lib PRIVATE "LINKER:--exclude-libs,ALL")
# Every symbol resolved at link time, but under clang's sanitizers: their runtime is linked
# into the executable, not into shared libraries.
if(NOT (SPARSEBODY_SANITIZERS AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  target_link_options(sparsebody_lib PRIVATE "LINKER:--no-undefined")
endif()

# cmake --install: the library, its headers, a CMake package (find_package(sparsebody
# CONFIG): the target sparsebody::sparsebody) and a pkg-config file. Both are relocatable:
# they find the headers and library relative to where they are installed, so a staged
# install (--prefix or DESTDIR) works as a final one.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS sparsebody_lib EXPORT sparsebodyTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SPARSEBODY_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sparsebody)
install(EXPORT sparsebodyTargets NAMESPACE sparsebody:: DESTINATION ${SPARSEBODY_CMAKE_DIR})
configure_package_config_file(sparsebodyConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/sparsebodyConfig.cmake INSTALL_DESTINATION ${SPARSEBODY_CMAKE_DIR})
# 0.x: only the same major and minor version satisfies a request (sparsebody/version.hpp).
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sparsebodyConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sparsebodyConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/sparsebodyConfigVersion.cmake DESTINATION ${SPARSEBODY_CMAKE_DIR})
file(RELATIVE_PATH SPARSEBODY_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(sparsebody.pc.in ${CMAKE_CURRENT_BINARY_DIR}/sparsebody.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sparsebody.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
