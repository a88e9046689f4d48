// The controller's own pseudo-random generator: xoshiro128** 1.1
// (Blackman & Vigna), seeded from one 64-bit seed through SplitMix64.
// Only integer operations and exact integer-to-float conversions are used,
// so an x86-64 host and a Cortex-M4 draw bit-identical numbers.
#pragma once

#include <cstdint>

#include "evite/random/splitmix64.hpp"

namespace evite::ctl {

/// xoshiro128** 1.1: 128-bit state, 32-bit outputs, period 2^128 - 1.
/// sim::WorldRng is the simulator's: double-precision Gaussians for the world's noise, which never runs on the robot.
class PortableRng {
 public:
  /// Seed the four state words from two SplitMix64 outputs.
  constexpr explicit PortableRng(std::uint64_t seed = 0) { reseed(seed); }

  /// Restart the stream from a seed; equal seeds give equal streams.
  constexpr void reseed(std::uint64_t seed) {
    std::uint64_t sm = seed;
    const std::uint64_t a = random::splitmix64(sm);
    const std::uint64_t b = random::splitmix64(sm);
    s_[0] = static_cast<std::uint32_t>(a);
    s_[1] = static_cast<std::uint32_t>(a >> 32);
    s_[2] = static_cast<std::uint32_t>(b);
    s_[3] = static_cast<std::uint32_t>(b >> 32);
    // the all-zero state is the one forbidden state
    if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0u) s_[0] = 1u;
  }

  /// The next 32-bit output.
  constexpr std::uint32_t next_u32() {
    const std::uint32_t result = rotl(s_[1] * 5u, 7) * 9u;
    const std::uint32_t t = s_[1] << 9;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 11);
    return result;
  }

  /// Uniform integer in [0, n) for n >= 1, without bias (Lemire 2019,
  /// multiply-and-reject). Consumes one or more outputs.
  constexpr std::uint32_t below(std::uint32_t n) {
    std::uint64_t m = static_cast<std::uint64_t>(next_u32()) * n;
    std::uint32_t low = static_cast<std::uint32_t>(m);
    if (low < n) {
      const std::uint32_t threshold = static_cast<std::uint32_t>(-n) % n;
      while (low < threshold) {
        m = static_cast<std::uint64_t>(next_u32()) * n;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32);
  }

  /// Uniform float in [0, 1) on the grid k * 2^-24: the top 24 bits of one
  /// output, converted exactly and scaled by an exact power of two.
  constexpr float uniform01() {
    constexpr float kTwoPowMinus24 = 1.0f / 16777216.0f;
    return static_cast<float>(next_u32() >> 8) * kTwoPowMinus24;
  }

  /// The raw state (for tests and snapshots).
  constexpr const std::uint32_t* state() const { return s_; }

 private:
  static constexpr std::uint32_t rotl(std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }
  std::uint32_t s_[4] = {1u, 0u, 0u, 0u};
};

}  // namespace evite::ctl
