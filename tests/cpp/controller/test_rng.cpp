// The generator: reference outputs, determinism, ranges and uniformity.
#include <cstdint>

#include "check.hpp"
#include "evite/controller/rng.hpp"

using evite::ctl::PortableRng;

// xoshiro128** 1.1 seeded by two SplitMix64 outputs, computed by an
// independent Python transcription of the reference C code
TEST_CASE("reference_outputs_match_independent_transcription") {
  const std::uint32_t seed0[6] = {0xDEC9045Du, 0x9A089D75u, 0xAB77D362u, 0xC3E16405u, 0x5C95A8DAu, 0x60DEA056u};
  const std::uint32_t seed42[6] = {0x69E85A2Au, 0xF843FAD0u, 0x0105185Fu, 0x8A1F1EA6u, 0xA66BE2A9u, 0x9844904Eu};
  PortableRng a(0), b(42);
  for (int k = 0; k < 6; ++k) {
    CHECK_EQ(a.next_u32(), seed0[k]);
    CHECK_EQ(b.next_u32(), seed42[k]);
  }
}

TEST_CASE("same_seed_same_stream_and_reseed_restarts") {
  PortableRng a(7), b(7), c(8);
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const std::uint32_t x = a.next_u32();
    CHECK_EQ(x, b.next_u32());
    differs = differs || (x != c.next_u32());
  }
  CHECK(differs);
  a.reseed(7);
  PortableRng d(7);
  for (int k = 0; k < 10; ++k) CHECK_EQ(a.next_u32(), d.next_u32());
}

TEST_CASE("below_is_in_range_and_uniform") {
  PortableRng r(1);
  const std::uint32_t n = 7;
  long hist[7] = {0};
  const long draws = 70000;
  for (long k = 0; k < draws; ++k) {
    const std::uint32_t v = r.below(n);
    CHECK(v < n);
    if (v < n) ++hist[v];
  }
  // chi-square with 6 degrees of freedom; 22.46 is its 0.999 quantile
  double chi2 = 0.0;
  for (long h : hist) {
    const double e = draws / 7.0;
    chi2 += (h - e) * (h - e) / e;
  }
  CHECK(chi2 < 22.46);
  CHECK_EQ(r.below(1), 0u);
}

TEST_CASE("uniform01_on_the_2_pow_minus_24_grid") {
  PortableRng r(3);
  double mean = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const float u = r.uniform01();
    CHECK(u >= 0.0f && u < 1.0f);
    const float scaled = u * 16777216.0f;
    CHECK(scaled == static_cast<float>(static_cast<std::uint32_t>(scaled)));
    mean += u;
  }
  mean /= 100000.0;
  CHECK_NEAR(mean, 0.5, 0.005);
}

TEST_MAIN()
