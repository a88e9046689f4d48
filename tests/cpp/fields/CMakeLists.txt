# C++ tests of the field tables' machinery, on a struct of every kind made up for them
evite_room_tests(fields evite_fields descriptors)
