// Simulator benchmarks: the full C++ loop, and raw Box2D doing the same physical work.
#pragma once

#include <cstdint>

#include "sim/arena.hpp"

namespace evite::sim {

struct BenchResult {
  int64_t robot_steps = 0;  ///< robot-steps simulated
  double seconds = 0;       ///< wall time of the loop
  double steps_per_s() const { return seconds > 0 ? double(robot_steps) / seconds : 0.0; }
};

/// `steps` control steps of the full loop per robot (IR with noise, motors
/// with noise, coverage, Braitenberg controller) with `robots` robots in one world.
BenchResult bench_sim(const Arena& arena, int64_t steps, int robots, uint64_t seed);

/// The reference: raw Box2D with one circle body among the arena's walls,
/// 8 ray casts and one Step of 32 ms per step, nothing else.
BenchResult bench_raw_box2d(const Arena& arena, int64_t steps);

/// The cost floor of the same work in plain float code, no Box2D: one disk in
/// the arena, each step eight rays of kIRRange against every wall, a
/// Braitenberg turn from the rays, the differential drive's kinematics over one
/// control step and the disk pushed out of the walls it overlaps. No noise, no
/// IR table, no coverage, no allocation in the loop.
BenchResult bench_floor(const Arena& arena, int64_t steps);

}  // namespace evite::sim
