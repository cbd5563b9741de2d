# VRChat's messages (Euler order by hand), the OSCQuery service over real HTTP, and the
# source end to end over loopback with liblo's encoder; mDNS through avahi-daemon when one
# runs.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json REQUIRED)
sparsebody_test(vrchat_tests vrchat_messages_test.cpp oscquery_service_test.cpp
  vrchat_source_test.cpp)
target_link_libraries(vrchat_tests PRIVATE sparsebody_drv_vrchat PkgConfig::LIBLO Boost::headers
  nlohmann_json::nlohmann_json)

# Its own binary: it replaces malloc to count allocations (not under the sanitizers).
if(NOT SPARSEBODY_SANITIZERS)
  sparsebody_test(vrchat_no_allocation_test no_allocation_test.cpp)
  target_link_libraries(vrchat_no_allocation_test PRIVATE sparsebody_drv_vrchat PkgConfig::LIBLO)
endif()
