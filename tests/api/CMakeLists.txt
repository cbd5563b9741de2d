# libsparsebody through its public headers only, linked as the shared library users get.
find_package(nlohmann_json REQUIRED)
add_executable(api_tests api_test.cpp)
target_include_directories(api_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(api_tests PRIVATE sparsebody::sparsebody GTest::gtest_main
  nlohmann_json::nlohmann_json sparsebody_warnings)
target_compile_definitions(api_tests PRIVATE SPARSEBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPARSEBODY_CLI="$<TARGET_FILE:sparsebody>")
add_dependencies(api_tests sparsebody)
gtest_discover_tests(api_tests DISCOVERY_TIMEOUT 60)

# Replaces malloc to count allocations, which the sanitizers' allocator forbids.
if(NOT SPARSEBODY_SANITIZERS)
  add_executable(api_no_allocation_test no_allocation_test.cpp)
  target_include_directories(api_no_allocation_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(api_no_allocation_test PRIVATE sparsebody::sparsebody GTest::gtest_main
    sparsebody_warnings)
  gtest_discover_tests(api_no_allocation_test DISCOVERY_TIMEOUT 60)
endif()

# The library exports the sparsebody::api names and nothing of the stages. Not under the
# sanitizers: their instrumentation adds symbols of its own, and that build is not shipped.
if(NOT SPARSEBODY_SANITIZERS)
  add_test(NAME api_exported_symbols
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols_test.sh $<TARGET_FILE:sparsebody_lib>)
endif()

# The installed package, as a downstream project gets it (examples/replay-check).
add_test(NAME api_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
set_tests_properties(api_package PROPERTIES TIMEOUT 300)
