# C++ tests of the robot's shared facts, built with the controller's strict
# flags (no exceptions, no RTTI) since the controller includes them.
evite_room_tests(robot "evite_robot;evite_controller_strict" ir)
