# C++ tests of what the two generators share, with the controller's strict
# flags (no exceptions, no RTTI) since the controller includes it.
evite_room_tests(random "evite_random;evite_controller_strict" splitmix64)
