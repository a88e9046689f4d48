# The firmware-like loop over a fake hardware layer (host build) and the
# controller benchmark; both use only the controller library.
add_executable(evite_firmware_host firmware/main_host.cpp)
target_link_libraries(evite_firmware_host PRIVATE evite_controller_strict)

add_executable(evite_bench_controller bench_controller.cpp)
target_link_libraries(evite_bench_controller PRIVATE evite_controller)
