sparsebody_test(daemon_tests config_test.cpp publisher_monitor_test.cpp)
find_package(spdlog REQUIRED)
target_link_libraries(daemon_tests PRIVATE sparsebody_daemon spdlog::spdlog)
# The test parses the shipped example, daemon/sparsebodyd.toml.
target_compile_definitions(daemon_tests PRIVATE SPARSEBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The real binaries against liblo's oscdump on loopback ports.
sparsebody_test(daemon_e2e_tests daemon_e2e_test.cpp vrchat_e2e_test.cpp)
target_link_libraries(daemon_e2e_tests PRIVATE sparsebody_daemon sparsebody_drv_polhemus PkgConfig::LIBLO)
target_compile_definitions(daemon_e2e_tests PRIVATE SPARSEBODYD="$<TARGET_FILE:sparsebodyd>"
  SPARSEBODY_CLI="$<TARGET_FILE:sparsebody>")
add_dependencies(daemon_e2e_tests sparsebodyd sparsebody)

# Its own binary: it replaces malloc to count allocations (not under the sanitizers).
if(NOT SPARSEBODY_SANITIZERS)
  sparsebody_test(daemon_no_allocation_test no_allocation_test.cpp)
  target_link_libraries(daemon_no_allocation_test PRIVATE sparsebody_daemon)
endif()

# What `cmake --install` puts where, and that the installed unit and binaries work.
add_test(NAME daemon_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
