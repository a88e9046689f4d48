// SplitMix64 against the reference outputs from state 0 (Vigna's
// splitmix64.c), at run time and at compile time.
#include <cstdint>

#include "check.hpp"
#include "evite/random/splitmix64.hpp"

using evite::random::splitmix64;

constexpr std::uint64_t second_output_from_zero() {
  std::uint64_t s = 0;
  splitmix64(s);
  return splitmix64(s);
}
static_assert(second_output_from_zero() == 0x6E789E6AA1B965F4ull, "usable in constant expressions");

TEST_CASE("the_first_outputs_are_the_reference_ones") {
  std::uint64_t s = 0;
  CHECK(splitmix64(s) == 0xE220A8397B1DCDAFull);
  CHECK(splitmix64(s) == 0x6E789E6AA1B965F4ull);
  CHECK(splitmix64(s) == 0x06C45D188009454Full);
  CHECK(s == 3 * 0x9E3779B97F4A7C15ull);
}

TEST_MAIN()
