// Box2D's profiling clock, switched off.
//
// b2World::Step times its own phases for b2World::GetProfile() with b2Timer,
// which reads gettimeofday several times a step: about a quarter of a phase-2
// step's time in a perf record here (docs/performance.md). Nothing in evite
// reads the profile, and the Debian build of Box2D 2.4.1 has no switch for it. Its calls to b2Timer go
// through the PLT, so these definitions, found before libbox2d's own in the
// symbol lookup of every executable and of the Python module, take their
// place: every timer reads 0 ms, and GetProfile() returns zeros. Box2D's
// dynamics do not depend on the profile. Configure with
// -DEVITE_BOX2D_PROFILE=ON to keep Box2D's clock.
//
// World's constructor calls box2d_clock_is_off(), so the linker always takes
// this file with the simulator.
#include "sim/box2d_clock.hpp"

#include <box2d/box2d.h>

namespace evite::sim {

bool box2d_clock_is_off() {
#ifdef EVITE_BOX2D_PROFILE
  return false;
#else
  return true;
#endif
}

double box2d_profile_probe_ms() {
  // 400 overlapping disks in one pile: one Step resolves thousands of contacts
  b2World world(b2Vec2(0.0f, 0.0f));
  b2CircleShape disk;
  disk.m_radius = 1.0f;
  for (int k = 0; k < 400; ++k) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(float(k % 20) * 0.5f, float(k / 20) * 0.5f);
    world.CreateBody(&def)->CreateFixture(&disk, 1.0f);
  }
  world.Step(1.0f / 60.0f, 8, 3);
  return double(world.GetProfile().step);
}

}  // namespace evite::sim

#ifndef EVITE_BOX2D_PROFILE
b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }
#endif
