// A case whose one check fails: the harness must fail the run (run by expect.cmake).
#include "check.hpp"

TEST_CASE("a check that fails") { CHECK(1 + 1 == 3); }

TEST_MAIN()
