// Fixed-point c * ln(c) table for exact incremental entropies.
//
// The entropy of a multiset of n items with counts c_k is
//   H = ln n - (1/n) sum_k c_k ln c_k = (n ln n - sum_k c_k ln c_k) / n.
// Each c ln c is stored once as a 64-bit integer in units of 2^-32, so the
// running sum over a window is an exact integer and an incremental update
// equals a full recount bit for bit. The table is computed at compile time
// by a logarithm made of IEEE double additions, multiplications and
// divisions only (no libm), so it is the same on every target.
#pragma once

#include <cstdint>

namespace evite::ctl {

/// Fixed-point scale of the c ln c table: values are in units of 2^-32.
inline constexpr double kClogcScale = 4294967296.0;

/// Natural logarithm of an integer c >= 1 from basic double operations:
/// c = m * 2^e with m in [sqrt(1/2), sqrt(2)), then
/// ln m = 2 atanh(z), z = (m - 1) / (m + 1), by a fixed 24-term series.
constexpr double deterministic_ln(std::uint32_t c) {
  constexpr double kLn2 = 0.693147180559945309417232121458176568;
  constexpr double kSqrt2 = 1.41421356237309504880168872420969808;
  int e = 0;
  std::uint32_t p = c;
  while (p > 1u) {
    p >>= 1;
    ++e;
  }
  double m = static_cast<double>(c);
  for (int k = 0; k < e; ++k) m = m / 2.0;  // exact
  if (m > kSqrt2) {
    m = m / 2.0;
    ++e;
  }
  const double z = (m - 1.0) / (m + 1.0);
  const double z2 = z * z;
  double term = z;
  double sum = 0.0;
  for (int k = 0; k < 24; ++k) {
    sum = sum + term / static_cast<double>(2 * k + 1);
    term = term * z2;
  }
  return static_cast<double>(e) * kLn2 + 2.0 * sum;
}

/// round(c ln c * 2^32), 0 for c = 0 and c = 1.
constexpr std::int64_t clogc_fixed(std::uint32_t c) {
  if (c <= 1u) return 0;
  const double v = static_cast<double>(c) * deterministic_ln(c) * kClogcScale;
  return static_cast<std::int64_t>(v + 0.5);
}

/// The table c ln c for c = 0..MaxCount, in units of 2^-32.
template <int MaxCount>
struct ClogcTable {
  static_assert(MaxCount >= 1 && MaxCount <= 65535, "counts are 16-bit");
  std::int64_t v[MaxCount + 1] = {};
  constexpr ClogcTable() {
    for (int c = 0; c <= MaxCount; ++c) v[c] = clogc_fixed(static_cast<std::uint32_t>(c));
  }
  constexpr std::int64_t operator[](int c) const { return v[c]; }
};

/// The entropy in nats of a multiset of n items whose fixed-point
/// sum of c ln c is clogc_sum (n ln n from the same table).
template <int MaxCount>
inline float entropy_from_sum(const ClogcTable<MaxCount>& table, int n, std::int64_t clogc_sum) {
  if (n <= 0) return 0.0f;
  std::int64_t num = table[n] - clogc_sum;
  if (num < 0) num = 0;
  constexpr float kInvScale = 1.0f / 4294967296.0f;  // exact power of two
  return (static_cast<float>(num) * kInvScale) / static_cast<float>(n);
}

}  // namespace evite::ctl
