# C++ tests of what the processor-in-the-loop firmware shares with the host
add_executable(embedded_test_wire test_wire.cpp)
target_include_directories(embedded_test_wire PRIVATE ${PROJECT_SOURCE_DIR}/cpp/embedded)
target_compile_options(embedded_test_wire PRIVATE -Wall -Wextra -fno-exceptions -fno-rtti)
add_test(NAME embedded.test_wire COMMAND embedded_test_wire)
