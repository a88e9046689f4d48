# C++ tests of what the two generators share, with the controller's strict
# flags (no exceptions, no RTTI) since the controller includes it.
add_executable(random_test_splitmix64 test_splitmix64.cpp)
target_link_libraries(random_test_splitmix64 PRIVATE evite_random evite_controller_strict)
target_compile_options(random_test_splitmix64 PRIVATE -Wall -Wextra)
add_test(NAME random.splitmix64 COMMAND random_test_splitmix64)
