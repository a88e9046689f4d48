# C++ tests of the controller library, each an executable run by ctest.
# They link the strict flags (no exceptions, no RTTI, EIGEN_NO_MALLOC) so
# the headers are proven to compile as the firmware compiles them.
set(EVITE_CONTROLLER_TESTS
  test_rng
  test_entropy
  test_clustering
  test_windows
  test_modes
  test_sampling
  test_table_file
  test_ram
  test_sensor_space
  test_babbling
  test_motor_vector
  test_table_fit
  test_window_storage
)
foreach(t IN LISTS EVITE_CONTROLLER_TESTS)
  add_executable(controller_${t} ${t}.cpp)
  target_link_libraries(controller_${t} PRIVATE evite_controller_strict)
  target_compile_options(controller_${t} PRIVATE -Wall -Wextra)
  add_test(NAME controller.${t} COMMAND controller_${t})
endforeach()
# test_ram compares its table with the one docs/controller.md prints
target_compile_definitions(controller_test_ram PRIVATE EVITE_CONTROLLER_DOC="${PROJECT_SOURCE_DIR}/docs/controller.md")

# determinism: the firmware example's fixed scenario (seed 2014, 500 steps)
# must reproduce its golden checksum; the QEMU run (make embedded) must
# reproduce the same output byte for byte
add_executable(controller_firmware_golden ${PROJECT_SOURCE_DIR}/cpp/examples/firmware/main_host.cpp)
target_link_libraries(controller_firmware_golden PRIVATE evite_controller_strict)
add_test(NAME controller.firmware_golden_checksum COMMAND controller_firmware_golden 2014 500 bfb08434)
