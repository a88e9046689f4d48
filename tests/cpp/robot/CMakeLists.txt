# C++ tests of the robot's shared facts, built with the controller's strict
# flags (no exceptions, no RTTI) since the controller includes them.
add_executable(robot_test_ir test_ir.cpp)
target_link_libraries(robot_test_ir PRIVATE evite_robot evite_controller_strict)
target_compile_options(robot_test_ir PRIVATE -Wall -Wextra)
add_test(NAME robot.ir COMMAND robot_test_ir)
