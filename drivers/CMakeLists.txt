# The device-source interface and what every replaying source shares; one library per
# source below it. A source depends on this folder and core only, never on another source
# or on what consumes its samples.
sparsebody_library(sparsebody_drivers STATIC device_source.cpp recorded_source.cpp)
target_link_libraries(sparsebody_drivers PUBLIC sparsebody_core)

add_subdirectory(simulated)
add_subdirectory(device_log)
add_subdirectory(live)
add_subdirectory(usbmon)
add_subdirectory(polhemus)
add_subdirectory(vmc_input)
add_subdirectory(hydra)
add_subdirectory(vrchat)
