// Box2D's profiling clock, switched off.
//
// b2World::Step times its own phases for b2World::GetProfile() with b2Timer,
// which reads gettimeofday several times a step: a fifth of a phase-2 step's
// time here (docs/performance.md). Nothing in evite reads the profile, and the
// Debian build of Box2D 2.4.1 has no switch for it. Its calls to b2Timer go
// through the PLT, so these definitions, found before libbox2d's own in the
// symbol lookup of every executable and of the Python module, take their
// place: every timer reads 0 ms, and GetProfile() returns zeros. Box2D's
// dynamics do not depend on the profile. Configure with
// -DEVITE_BOX2D_PROFILE=ON to keep Box2D's clock.
//
// World's constructor calls box2d_clock_is_off(), so the linker always takes
// this file with the simulator.
#include "sim/box2d_clock.hpp"

#include <box2d/b2_timer.h>

namespace evite::sim {

bool box2d_clock_is_off() {
#ifdef EVITE_BOX2D_PROFILE
  return false;
#else
  return true;
#endif
}

}  // namespace evite::sim

#ifndef EVITE_BOX2D_PROFILE
b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }
#endif
