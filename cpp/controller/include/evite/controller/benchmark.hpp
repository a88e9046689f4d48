// The decide + update benchmark scenario, shared by the benchmark
// executable and the Python binding. The caller supplies the clock, so the
// library itself stays free of <chrono>.
#pragma once

#include <cstdint>

#include "evite/controller/controller.hpp"

namespace evite::ctl {

/// Fill c with n_s random sensor centres and n_a motor centres on a
/// circle, boxes of +-60 steps/s around them, and every window full of
/// random next states (so every state is out of babbling, the mode mix is
/// the 95 / 5 % of the paper). Returns the configure status.
template <class C>
Status setup_benchmark(C* c, int n_s, int n_a, std::uint64_t seed) {
  constexpr int SD = C::kSensorDim, MD = C::kMotorDim;
  static_assert(MD == 2, "the benchmark places motor centres in a plane");
  if (n_s > C::kMaxSensorClusters || n_a > C::kMaxActionClusters || n_s < 1 || n_a < 1)
    return Status::CapacityExceeded;
  PortableRng r(seed);
  float s[C::kMaxSensorClusters * SD];
  float m[C::kMaxActionClusters * MD], lo[C::kMaxActionClusters * MD], hi[C::kMaxActionClusters * MD];
  for (int k = 0; k < n_s * SD; ++k) s[k] = 4095.0f * r.uniform01();
  // centres on a square spiral of pitch 150 steps/s: boxes of +-60 never overlap
  for (int j = 0; j < n_a; ++j) {
    m[MD * j] = -900.0f + 150.0f * static_cast<float>(j % 12);
    m[MD * j + 1] = -900.0f + 150.0f * static_cast<float>(j / 12);
    for (int d = 0; d < MD; ++d) {
      lo[MD * j + d] = m[MD * j + d] - 60.0f;
      hi[MD * j + d] = m[MD * j + d] + 60.0f;
    }
  }
  ControllerParams p;
  p.lam = static_cast<std::uint32_t>(C::kLambda);
  p.mu = static_cast<std::uint32_t>(C::kMu);
  const Status st = c->configure(p, n_s, n_a, s, m, lo, hi).status;
  if (st != Status::Ok) return st;
  for (int i = 0; i < n_s; ++i)
    for (int j = 0; j < n_a; ++j)
      for (int t = 0; t < C::kLambda; ++t) c->add_transition(i, j, static_cast<int>(r.below(n_s)));
  c->reseed(seed);
  return Status::Ok;
}

/// Sensor readings for the benchmark: near random centres of c.
template <class C, int N>
void benchmark_inputs(const C& c, float (&out)[N][C::kSensorDim], std::uint64_t seed) {
  PortableRng r(seed ^ 0xB3Cu);
  for (int t = 0; t < N; ++t) {
    const float* centre = c.sensor_centre(static_cast<int>(r.below(c.n_sensor_clusters())));
    for (int d = 0; d < C::kSensorDim; ++d) out[t][d] = centre[d] + 40.0f * (r.uniform01() - 0.5f);
  }
}

/// Nanoseconds per step() over `steps` steps on a prepared controller;
/// now_ns() returns a monotonic time in nanoseconds.
template <class C, class NowNs>
double time_steps(C* c, long steps, std::uint64_t seed, NowNs now_ns, std::uint64_t* checksum) {
  constexpr int kInputs = 1024;
  static_assert((kInputs & (kInputs - 1)) == 0, "power of two");
  float inputs[kInputs][C::kSensorDim];
  benchmark_inputs(*c, inputs, seed);
  float motor[C::kMotorDim];
  std::uint64_t sum = 0;
  const std::uint64_t t0 = now_ns();
  for (long t = 0; t < steps; ++t) {
    Decision d;
    c->step(inputs[t & (kInputs - 1)], motor, &d);
    sum += static_cast<std::uint64_t>(d.action);
  }
  const std::uint64_t t1 = now_ns();
  if (checksum) *checksum = sum;
  const double ns = static_cast<double>(t1 - t0);
  return steps > 0 ? ns / static_cast<double>(steps) : 0.0;
}

}  // namespace evite::ctl
