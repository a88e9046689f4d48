// The fixed-point c ln c table and entropies against libm in double.
#include <cmath>
#include <cstdint>

#include "check.hpp"
#include "evite/controller/entropy.hpp"

using namespace evite::ctl;

TEST_CASE("deterministic_ln_matches_libm") {
  for (std::uint32_t c = 1; c <= 65535; ++c) {
    const double ref = std::log(static_cast<double>(c));
    CHECK_NEAR(deterministic_ln(c), ref, 4e-15 * (1.0 + ref));
  }
}

TEST_CASE("clogc_table_is_rounded_c_ln_c") {
  static constexpr ClogcTable<500> t{};
  CHECK_EQ(t[0], 0);
  CHECK_EQ(t[1], 0);
  for (int c = 2; c <= 500; ++c) {
    // rounded to the nearest unit of 2^-32, not truncated: within half a unit, and the 0.06 units by which
    // libm's logarithm and the table's series may differ at c ln c <= 3,108 (4e-15 relative)
    const double ref = c * std::log(static_cast<double>(c)) * kClogcScale;
    CHECK_NEAR(static_cast<double>(t[c]), ref, 0.56);
  }
}

TEST_CASE("entropy_from_sum_matches_direct_formula") {
  static constexpr ClogcTable<500> t{};
  // counts {3, 1, 4, 1, 5}: n = 14
  const int counts[5] = {3, 1, 4, 1, 5};
  std::int64_t sum = 0;
  int n = 0;
  double h = 0.0;
  for (int c : counts) {
    sum += t[c];
    n += c;
  }
  for (int c : counts) h -= (c / 14.0) * std::log(c / 14.0);
  CHECK_NEAR(entropy_from_sum(t, n, sum), h, 1e-6);
  CHECK_EQ(entropy_from_sum(t, 0, 0), 0.0f);
  // one distinct value: entropy exactly 0
  CHECK_EQ(entropy_from_sum(t, 9, t[9]), 0.0f);
}

TEST_MAIN()
