// The wire format of the processor-in-the-loop link: every float crosses
// exactly. Oracles: the C library's strtof() reads what format_float()
// writes, and parse_float() reads what printf("%a") writes, to the same bits.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "check.hpp"
#include "wire.hpp"

using namespace evite::wire;

static std::uint32_t bits_of(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
static float float_of(std::uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

// every finite float class: zeros, subnormals, normals of every exponent, extremes
TEST_CASE("format_then_strtof_and_parse_give_the_same_bits") {
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  int bad_libc = 0, bad_own = 0, checked = 0;
  const std::uint32_t fixed[] = {0u, 0x80000000u, 1u, 0x807FFFFFu, 0x00800000u, 0x7F7FFFFFu, 0xFF7FFFFFu, 0x3F800000u,
                                 0x447A0000u /* 1000 */, 0x457FF000u /* 4095 */, 0x3DCCCCCDu /* 0.1 */};
  for (int k = 0; k < 200000 + 11; ++k) {
    std::uint32_t b;
    if (k < 11) {
      b = fixed[k];
    } else {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      b = static_cast<std::uint32_t>(x >> 16);
      if (((b >> 23) & 0xFFu) == 0xFFu) continue;  // the wire carries finite values
    }
    const float f = float_of(b);
    char s[kMaxFloatChars];
    const std::size_t n = format_float(f, s);
    CHECK(n < kMaxFloatChars && std::strlen(s) == n);
    char* end = nullptr;
    bad_libc += bits_of(std::strtof(s, &end)) != b || *end != '\0';
    float g = 0.0f;
    bad_own += !parse_float(s, n, &g) || bits_of(g) != b;
    ++checked;
  }
  CHECK_EQ(bad_libc, 0);
  CHECK_EQ(bad_own, 0);
  CHECK(checked > 190000);
}

TEST_CASE("parse_reads_printf_hex_and_integers") {
  const float values[] = {0.0f, -0.0f, 1.0f, -2.5f, 4095.0f, 1e-45f, 1.17549435e-38f, 3.4028235e38f, 67.19f, -999.937f};
  for (float f : values) {
    char s[64];
    std::snprintf(s, sizeof s, "%a", static_cast<double>(f));
    float g = 1.0f;
    CHECK(parse_float(s, std::strlen(s), &g));
    CHECK_EQ(bits_of(g), bits_of(f));
    std::snprintf(s, sizeof s, "%A", static_cast<double>(f));  // upper case too
    CHECK(parse_float(s, std::strlen(s), &g) && bits_of(g) == bits_of(f));
  }
  float g = 0.0f;
  CHECK(parse_float("4095", 4, &g) && g == 4095.0f);
  CHECK(parse_float("-16777216", 9, &g) && g == -16777216.0f);
  CHECK(parse_float("0x1.8p1", 7, &g) && g == 3.0f);
  CHECK(parse_float("0x.8p0", 6, &g) && g == 0.5f);
  CHECK(parse_float("0x10", 4, &g) && g == 16.0f);
}

TEST_CASE("parse_refuses_what_is_not_an_exact_float") {
  const char* bad[] = {"", "-", "0x", "0xp3", "0x1p", "1.5", "12a", "16777217", "0x1.0000001p0" /* 25 bits */,
                       "0x1p128", "0x1p-150", "nan", "inf", "0x1p+3 ", "+-1", "0x1.8p1x"};
  for (const char* s : bad) {
    float g = 0.0f;
    const bool ok = parse_float(s, std::strlen(s), &g);
    if (ok) std::fprintf(stderr, "accepted '%s'\n", s);
    CHECK(!ok);
  }
}

TEST_CASE("split_words_counts_and_overflows") {
  const char* w[3];
  std::size_t l[3];
  const char* line = "  seed\t42 \r";
  CHECK_EQ(split_words(line, std::strlen(line), w, l, 3), 2);
  CHECK(word_is(w[0], l[0], "seed") && word_is(w[1], l[1], "42"));
  CHECK_EQ(split_words("a b c d", 7, w, l, 3), 4);  // more than allowed
  CHECK_EQ(split_words("   ", 3, w, l, 3), 0);
  CHECK(!word_is("seeds", 5, "seed"));
}

TEST_MAIN()
