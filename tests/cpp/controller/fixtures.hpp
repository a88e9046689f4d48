// Small controllers with hand-placed clusters for the tests.
#pragma once

#include <cstdint>

#include "evite/controller/controller.hpp"

namespace evite_test {

/// Sensor centre i sits at (1000 i, 0, ..., 0); motor centre j on a line
/// (-900 + 300 j, 100 j - 400) with a box of +-120 around it, so that every
/// box point is nearest its own centre.
template <class C>
evite::ctl::Outcome configure_line(C* c, const evite::ctl::ControllerParams& p, int n_s, int n_a) {
  float s[C::kMaxSensorClusters * 8] = {};
  float m[C::kMaxActionClusters * 2] = {}, lo[C::kMaxActionClusters * 2] = {}, hi[C::kMaxActionClusters * 2] = {};
  // sizes above the capacity fill only what fits; configure refuses them
  for (int i = 0; i < n_s && i < C::kMaxSensorClusters; ++i) s[i * 8] = 1000.0f * static_cast<float>(i);
  for (int j = 0; j < n_a && j < C::kMaxActionClusters; ++j) {
    m[2 * j] = -900.0f + 300.0f * static_cast<float>(j);
    m[2 * j + 1] = 100.0f * static_cast<float>(j) - 400.0f;
    for (int d = 0; d < 2; ++d) {
      lo[2 * j + d] = m[2 * j + d] - 120.0f;
      hi[2 * j + d] = m[2 * j + d] + 120.0f;
    }
  }
  return c->configure(p, n_s, n_a, s, m, lo, hi);
}

/// Parameters with window lengths lam and mu, the rest the defaults.
inline evite::ctl::ControllerParams params(std::uint32_t lam, std::uint32_t mu) {
  evite::ctl::ControllerParams p;
  p.lam = lam;
  p.mu = mu;
  return p;
}

/// The same with a babbling threshold.
inline evite::ctl::ControllerParams params(std::uint32_t lam, std::uint32_t mu, std::uint32_t babble_threshold) {
  evite::ctl::ControllerParams p = params(lam, mu);
  p.babble_threshold = babble_threshold;
  return p;
}

/// A sensor reading in cluster i of configure_line.
inline void sensor_of(int i, float out[8]) {
  for (int d = 0; d < 8; ++d) out[d] = 0.0f;
  out[0] = 1000.0f * static_cast<float>(i) + 3.0f;
  out[3] = 50.0f;
}

/// A motor vector in cluster j of configure_line.
inline void motor_of(int j, float out[2]) {
  out[0] = -900.0f + 300.0f * static_cast<float>(j) + 10.0f;
  out[1] = 100.0f * static_cast<float>(j) - 400.0f - 5.0f;
}

}  // namespace evite_test
