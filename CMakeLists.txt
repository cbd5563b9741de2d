cmake_minimum_required(VERSION 3.25)
# The version's one definition is the file VERSION: the libraries, `sparsebody --version`,
# the installed CMake package and pkg-config file, and the weight files the training code
# exports (training/sparsebody_train/export.py) all read it.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" SPARSEBODY_VERSION LIMIT_COUNT 1
  REGEX "^[0-9]+\\.[0-9]+\\.[0-9]+$")
if(NOT SPARSEBODY_VERSION)
  message(FATAL_ERROR "VERSION: the first line must be MAJOR.MINOR.PATCH")
endif()
project(sparsebody VERSION ${SPARSEBODY_VERSION} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SPARSEBODY_WERROR "Treat warnings in project code as errors" ON)
option(SPARSEBODY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPARSEBODY_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SPARSEBODY_SANITIZERS "Build for the sanitizers (skips tests that replace the allocator)" OFF)
option(SPARSEBODY_FUZZ "Build the fuzz targets with libFuzzer (clang; fuzz/)" OFF)
if(SPARSEBODY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SPARSEBODY_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library the targets link, not only in the targets.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Eigen picks its vector kernels at compile time: x86-64's baseline is SSE2 only, about half
# the speed of AVX2+FMA on the network's products. x86-64-v3 (AVX2, FMA: Intel Haswell and
# AMD Excavator, 2013-15, or later) is the default; "native" targets the building machine,
# an empty value the compiler's baseline. Every target gets it, so that Eigen's types have
# one layout across the program.
set(SPARSEBODY_X86_LEVEL "x86-64-v3" CACHE STRING "-march for x86-64 builds (empty: compiler default)")
if(SPARSEBODY_X86_LEVEL AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  add_compile_options(-march=${SPARSEBODY_X86_LEVEL})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)

# Project-wide warning set, applied per target so third-party code is untouched.
add_library(sparsebody_warnings INTERFACE)
target_compile_options(sparsebody_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wdouble-promotion
  # GCC 12 at -O3 reports impossible overlaps inside std::string (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${SPARSEBODY_WERROR}>:-Werror>)

# libsparsebody (api/) is a shared library that links every stage's static library, so
# they are all built position-independent. Nothing relies on symbol interposition, so a
# library's calls to its own functions stay direct and inlinable, as without -fPIC.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

# sparsebody/version.hpp, from VERSION: the library's public header, also read by the tools.
configure_file(api/sparsebody/version.hpp.in ${PROJECT_BINARY_DIR}/generated/sparsebody/version.hpp
  @ONLY)
add_library(sparsebody_version INTERFACE)
target_include_directories(sparsebody_version INTERFACE ${PROJECT_SOURCE_DIR}/api
  ${PROJECT_BINARY_DIR}/generated)

# Math is built optimised even in Debug: Eigen at -O0 makes the tests crawl.
function(sparsebody_library name)
  add_library(${name} ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE sparsebody_warnings)
endfunction()

# Data flow, left to right: core <- drivers (device sources); core <- mocap; core <-
# pipeline <- model <- tracker (the streaming seam, which reads sources) <- api
# (libsparsebody, the tracker for other programs); tracker <- publish
# (outputs) <- viewer (the web page and its server) <- daemon (sparsebodyd's config and wiring) <- cli. dataset
# (training export) and eval run the tracker over simulated devices for mocap takes.
add_subdirectory(core)
add_subdirectory(mocap)
add_subdirectory(drivers)
add_subdirectory(pipeline)
add_subdirectory(model)
add_subdirectory(tracker)
add_subdirectory(api)
add_subdirectory(publish)
add_subdirectory(viewer)
add_subdirectory(daemon)
add_subdirectory(dataset)
add_subdirectory(eval)
add_subdirectory(cli)

if(SPARSEBODY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)  # needs the tests' fixtures for its seeds
endif()
if(SPARSEBODY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
