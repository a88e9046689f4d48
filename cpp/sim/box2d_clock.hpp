// Box2D's profiling clock (see box2d_clock.cpp).
#pragma once

namespace evite::sim {

/// True when this build replaces Box2D's profiling clock by one that reads
/// 0 ms (the default); false with -DEVITE_BOX2D_PROFILE=ON.
bool box2d_clock_is_off();

/// b2World::GetProfile().step after one Step of a world heavy enough to take
/// milliseconds: 0 when the replacement clock is the one Box2D calls, > 0
/// when Box2D's own clock runs. Checks the symbol lookup of the running
/// binary or module.
double box2d_profile_probe_ms();

}  // namespace evite::sim
