# One fuzz target per parser of outside input (docs/fuzzing.md), each on the entry point
# production uses. With SPARSEBODY_FUZZ (clang: the asan preset) they are libFuzzer
# binaries, and ctest runs each for SPARSEBODY_FUZZ_SECONDS on its corpus; in other builds
# (GCC) the same targets are linked with replay_main.cpp and ctest runs every seed and every
# regression input (regressions/<target>/) through them once.
set(SPARSEBODY_FUZZ_SECONDS 10 CACHE STRING "How long ctest runs each fuzz target (libFuzzer builds)")
find_package(Boost 1.74 REQUIRED)

set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_executable(fuzz_seed_corpus seed_corpus.cpp ${PROJECT_SOURCE_DIR}/tests/mocap/source_bvh_fixture.cpp)
target_include_directories(fuzz_seed_corpus PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_seed_corpus PRIVATE sparsebody_mocap sparsebody_drv_simulated
  sparsebody_drv_device_log sparsebody_publish sparsebody_drv_polhemus sparsebody_usbmon
  sparsebody_warnings)
add_test(NAME fuzz_seed_corpus COMMAND fuzz_seed_corpus ${corpus} ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz_seed_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus)

function(sparsebody_fuzz_target name dictionary)
  set(target ${name}_fuzzer)
  if(SPARSEBODY_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${target}.cpp replay_main.cpp)
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARGN} sparsebody_warnings)
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set(inputs ${corpus}/${target})
  if(EXISTS ${regressions})
    list(APPEND inputs ${regressions})
  endif()
  if(SPARSEBODY_FUZZ)
    set(options -max_total_time=${SPARSEBODY_FUZZ_SECONDS} -seed=1 -print_final_stats=1
      -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}-)
    if(dictionary)
      list(APPEND options -dict=${CMAKE_CURRENT_SOURCE_DIR}/dictionaries/${dictionary})
    endif()
    add_test(NAME fuzz_${name} COMMAND ${target} ${options} ${inputs})
  else()
    add_test(NAME fuzz_${name} COMMAND ${target} ${inputs})
  endif()
  set_tests_properties(fuzz_${name} PROPERTIES FIXTURES_REQUIRED fuzz_corpus TIMEOUT 300)
endfunction()

sparsebody_fuzz_target(bvh bvh.dict sparsebody_mocap)
sparsebody_fuzz_target(device_log device_log.dict sparsebody_drv_device_log)
sparsebody_fuzz_target(safetensors "" sparsebody_model)
sparsebody_fuzz_target(config toml.dict sparsebody_daemon)
sparsebody_fuzz_target(osc osc.dict sparsebody_drv_vmc_input sparsebody_drv_vrchat)
sparsebody_fuzz_target(hydra "" sparsebody_drv_hydra)
sparsebody_fuzz_target(polhemus "" sparsebody_drv_polhemus)
sparsebody_fuzz_target(usbmon "" sparsebody_usbmon)
sparsebody_fuzz_target(http http.dict sparsebody_viewer sparsebody_drv_vrchat Boost::headers)
