// Box2D's profiling clock: replaced (the default build) or Box2D's own.
#include <cstdio>

#include "check.hpp"
#include "sim/box2d_clock.hpp"

using namespace evite::sim;

TEST_CASE("box2d_calls_the_clock_this_build_chose") {
  const double ms = box2d_profile_probe_ms();
  std::printf("Box2D profile of the probe's Step: %g ms (%s clock)\n", ms, box2d_clock_is_off() ? "replaced" : "Box2D's");
  if (box2d_clock_is_off()) {
    CHECK(ms == 0.0);  // Box2D's Step read the replacement, in this executable's symbol lookup
  } else {
    CHECK(ms > 0.0);  // a pile of 400 disks takes well over the clock's microsecond
  }
}

TEST_MAIN()
