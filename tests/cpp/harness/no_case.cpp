// A test file that registers no case: the harness must fail it (run by expect.cmake).
#include "check.hpp"

TEST_MAIN()
