# C++ tests of the controller library, each an executable run by ctest.
# They link the strict flags (no exceptions, no RTTI, EIGEN_NO_MALLOC) so
# the headers are proven to compile as the firmware compiles them.
evite_room_tests(controller evite_controller_strict
  rng entropy clustering windows modes sampling table_file ram sensor_space babbling motor_vector table_fit
  window_storage score_cache large_tables motor_rivals)
# test_ram compares its table with the one docs/controller.md prints
target_compile_definitions(test_controller_ram PRIVATE EVITE_CONTROLLER_DOC="${PROJECT_SOURCE_DIR}/docs/controller.md")

# determinism: the firmware example's fixed scenario (seed 2014, 500 steps)
# must reproduce its golden checksum; the QEMU run (make embedded) must
# reproduce the same output byte for byte
add_executable(controller_firmware_golden ${PROJECT_SOURCE_DIR}/cpp/examples/firmware/main_host.cpp)
target_link_libraries(controller_firmware_golden PRIVATE evite_controller_strict)
add_test(NAME controller.firmware_golden_checksum COMMAND controller_firmware_golden 2014 500 bfb08434)
set_tests_properties(controller.firmware_golden_checksum PROPERTIES TIMEOUT ${EVITE_TEST_TIMEOUT})
