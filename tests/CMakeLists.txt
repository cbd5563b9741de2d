find_package(GTest REQUIRED)
include(GoogleTest)
# liblo decodes what our OSC encoder writes (tests/support/osc_decode.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)

function(sparsebody_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main sparsebody_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

sparsebody_test(core_tests
  core/rotation_test.cpp core/skeleton_test.cpp core/forward_kinematics_test.cpp)
target_link_libraries(core_tests PRIVATE sparsebody_core)

sparsebody_test(mocap_tests
  mocap/source_bvh_fixture.cpp mocap/bvh_reader_test.cpp mocap/bvh_writer_test.cpp
  mocap/length_units_test.cpp mocap/retarget_test.cpp mocap/resample_test.cpp)
target_link_libraries(mocap_tests PRIVATE sparsebody_mocap)

sparsebody_test(drivers_tests
  drivers/device_simulator_test.cpp drivers/device_log_test.cpp drivers/recorded_source_test.cpp
  drivers/live_source_test.cpp)
target_link_libraries(drivers_tests PRIVATE sparsebody_drv_simulated sparsebody_drv_device_log
  sparsebody_drv_live sparsebody_mocap)

sparsebody_test(pipeline_tests
  pipeline/aligner_test.cpp pipeline/features_test.cpp pipeline/feature_window_test.cpp
  pipeline/calibration_test.cpp)
# The offline rule is the tracker's offline replay (tests/support/offline_alignment.hpp).
target_link_libraries(pipeline_tests PRIVATE sparsebody_tracker sparsebody_drv_simulated
  sparsebody_mocap)

sparsebody_test(tracker_tests tracker/body_tracker_test.cpp)
target_link_libraries(tracker_tests PRIVATE sparsebody_tracker sparsebody_drv_simulated
  sparsebody_mocap)
target_compile_definitions(tracker_tests PRIVATE SPARSEBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Their own binaries: they replace malloc to count allocations, which the sanitizers' own
# allocator forbids, so the sanitizer build leaves them out.
if(NOT SPARSEBODY_SANITIZERS)
  sparsebody_test(pipeline_no_allocation_test pipeline/no_allocation_test.cpp)
  target_link_libraries(pipeline_no_allocation_test PRIVATE sparsebody_pipeline)
  sparsebody_test(tracker_no_allocation_test tracker/no_allocation_test.cpp)
  target_link_libraries(tracker_no_allocation_test PRIVATE sparsebody_tracker
    sparsebody_drv_simulated sparsebody_mocap)
  target_compile_definitions(tracker_no_allocation_test PRIVATE
    SPARSEBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

sparsebody_test(cli_tests cli/cli_test.cpp cli/features_cli_test.cpp cli/replay_publish_test.cpp
  cli/capture_cli_test.cpp mocap/source_bvh_fixture.cpp)
target_link_libraries(cli_tests PRIVATE sparsebody_mocap sparsebody_drv_simulated
  sparsebody_drv_device_log sparsebody_drv_polhemus sparsebody_pipeline PkgConfig::LIBLO)
target_compile_definitions(cli_tests PRIVATE SPARSEBODY_CLI="$<TARGET_FILE:sparsebody>")
add_dependencies(cli_tests sparsebody)

sparsebody_test(model_tests model/parity_test.cpp model/model_file_test.cpp
  model/embedding_schedule_test.cpp)
target_link_libraries(model_tests PRIVATE sparsebody_model)
target_compile_definitions(model_tests PRIVATE SPARSEBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Python training code, end to end on a tiny dataset (a few seconds per stage).
add_test(NAME training_smoke
  COMMAND bash ${PROJECT_SOURCE_DIR}/training/smoke_test.sh $<TARGET_FILE:sparsebody>)
set_tests_properties(training_smoke PROPERTIES TIMEOUT 900)
# Its unit tests (training-window sampling, motion embeddings).
add_test(NAME training_units
  COMMAND /usr/bin/python3 -m unittest discover -s tests -t .
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/training)


sparsebody_test(publish_tests publish/osc_writer_test.cpp publish/unity_frame_test.cpp
  publish/publishers_test.cpp)
target_link_libraries(publish_tests PRIVATE sparsebody_publish PkgConfig::LIBLO)

add_subdirectory(daemon)
add_subdirectory(api)

# replay --out-json / --out-csv against docs/schema/ticks-v1.schema.json (python3-jsonschema).
add_test(NAME replay_output
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/replay_output_test.py
    $<TARGET_FILE:sparsebody> ${PROJECT_SOURCE_DIR})

add_subdirectory(drivers/polhemus)
add_subdirectory(drivers/vmc_input)
add_subdirectory(drivers/hydra)
add_subdirectory(drivers/vrchat)

sparsebody_test(udev_rules_test drivers/udev_rules_test.cpp)
target_link_libraries(udev_rules_test PRIVATE sparsebody_drv_hydra sparsebody_drv_polhemus)
target_compile_definitions(udev_rules_test PRIVATE SPARSEBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The web viewer: its server over real sockets, and the page in a real browser (Debian's
# chromium, headless, driven by puppeteer-core from npm) while sparsebodyd replays the demo.
sparsebody_test(viewer_tests viewer/view_server_test.cpp)
target_link_libraries(viewer_tests PRIVATE sparsebody_viewer)
add_test(NAME viewer_browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/browser_test.sh $<TARGET_FILE:sparsebody>
    $<TARGET_FILE:sparsebodyd> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/test-artifacts)
set_tests_properties(viewer_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
