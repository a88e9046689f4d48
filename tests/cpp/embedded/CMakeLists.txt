# C++ tests of what the processor-in-the-loop firmware shares with the host, under the firmware's flags
evite_room_tests(embedded "" wire)
target_include_directories(test_embedded_wire PRIVATE ${PROJECT_SOURCE_DIR}/cpp/embedded)
target_compile_options(test_embedded_wire PRIVATE -fno-exceptions -fno-rtti)
