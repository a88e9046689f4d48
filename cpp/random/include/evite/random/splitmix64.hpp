// SplitMix64 (Steele, Lea & Flood 2014), the seed expander of both the
// simulator's generator (cpp/sim/rng.hpp) and the controller's
// (evite/controller/rng.hpp). Header-only, integer-only and constexpr, so
// that it runs alike on the host and the Cortex-M4.
#pragma once

#include <cstdint>

namespace evite::random {

/// One SplitMix64 step: advances state and returns the next 64-bit output.
constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace evite::random
