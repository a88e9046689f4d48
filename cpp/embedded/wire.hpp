// The text protocol between the simulator on a host and the controller on
// the robot's processor (docs/controller.md, "Processor in the loop"): one
// line per message, numbers as C99 hexadecimal floats so that every float
// crosses the wire exactly. No heap, no libc formatting: the firmware and
// the host tool share this header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace evite::wire {

/// Longest line either side sends or accepts, the newline excluded.
inline constexpr std::size_t kMaxLine = 192;
/// Longest hexadecimal float format_float() writes ("-0x1.fffffep-126" and the NUL).
inline constexpr std::size_t kMaxFloatChars = 20;

// the commands the host sends besides a step line of 8 numbers
inline constexpr const char* kCmdEpoch = "epoch";  ///< a new epoch: forget the previous (state, action)
inline constexpr const char* kCmdSeed = "seed";    ///< "seed N": restart the generator from controller_seed(N)
inline constexpr const char* kCmdLoad = "load";    ///< load the table of the update slot
inline constexpr const char* kCmdStats = "stats";  ///< steps and timer ticks spent in step()
inline constexpr const char* kCmdQuit = "quit";    ///< stop the firmware (exit status 0)

// the first word of the firmware's answers
inline constexpr const char* kReady = "ready";      ///< a table is loaded; its sizes follow
inline constexpr const char* kRefused = "refused";  ///< a table was refused; the status and the reason follow
inline constexpr const char* kOk = "ok";            ///< a command was done
inline constexpr const char* kError = "error";      ///< a line was not understood; the reason follows

/// Writes f as a C99 hexadecimal float ("0x1.8p+1", "-0x0p+0",
/// "0x0.000002p-126" for the smallest subnormal, "inf", "nan") and a NUL to
/// out (at least kMaxFloatChars bytes); returns the characters written.
/// strtof() reads it back to the same float.
inline std::size_t format_float(float f, char* out) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  std::size_t n = 0;
  if (b >> 31) out[n++] = '-';
  const std::uint32_t e = (b >> 23) & 0xFFu, m = b & 0x7FFFFFu;
  auto put = [&](const char* s) {
    while (*s) out[n++] = *s++;
  };
  if (e == 0xFFu) {
    put(m ? "nan" : "inf");
    out[n] = '\0';
    return n;
  }
  put(e == 0 ? "0x0" : "0x1");
  // 23 fraction bits as 6 hex digits (the last one holds 3 bits), trailing zeros dropped
  std::uint32_t frac = m << 1;
  int digits = 6;
  while (digits > 0 && (frac & 0xFu) == 0) {
    frac >>= 4;
    --digits;
  }
  if (digits > 0) {
    out[n++] = '.';
    for (int k = digits - 1; k >= 0; --k) out[n++] = "0123456789abcdef"[(frac >> (4 * k)) & 0xFu];
  }
  int exp = e == 0 ? (m ? -126 : 0) : static_cast<int>(e) - 127;
  out[n++] = 'p';
  out[n++] = exp < 0 ? '-' : '+';
  if (exp < 0) exp = -exp;
  char tmp[4];
  int t = 0;
  do {
    tmp[t++] = static_cast<char>('0' + exp % 10);
    exp /= 10;
  } while (exp);
  while (t) out[n++] = tmp[--t];
  out[n] = '\0';
  return n;
}

/// Reads one number from s[0..len): a hexadecimal float ([+-]0x h[.h] [p[+-]d])
/// or a decimal integer, either exactly representable as a float (the wire
/// carries exact floats only). Returns false for anything else.
inline bool parse_float(const char* s, std::size_t len, float* out) {
  std::size_t k = 0;
  bool neg = false;
  if (k < len && (s[k] == '+' || s[k] == '-')) neg = s[k++] == '-';
  std::uint64_t mant = 0;  // significant digits, at most 60 bits
  int exp2 = 0;            // value = mant * 2^exp2
  bool any = false;
  auto hexval = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  if (k + 1 < len && s[k] == '0' && (s[k + 1] == 'x' || s[k + 1] == 'X')) {
    k += 2;
    bool point = false;
    for (; k < len; ++k) {
      if (s[k] == '.' && !point) {
        point = true;
        continue;
      }
      const int v = hexval(s[k]);
      if (v < 0) break;
      any = true;
      if (mant >> 56) {  // more digits than any float needs: only zeros may follow
        if (v != 0) return false;
        if (!point) exp2 += 4;
        continue;
      }
      mant = mant * 16 + static_cast<std::uint64_t>(v);
      if (point) exp2 -= 4;
    }
    if (!any) return false;
    if (k < len && (s[k] == 'p' || s[k] == 'P')) {
      ++k;
      bool eneg = false;
      if (k < len && (s[k] == '+' || s[k] == '-')) eneg = s[k++] == '-';
      int e = 0;
      bool edig = false;
      for (; k < len && s[k] >= '0' && s[k] <= '9'; ++k) {
        edig = true;
        if (e < 100000) e = e * 10 + (s[k] - '0');
      }
      if (!edig) return false;
      exp2 += eneg ? -e : e;
    }
  } else {
    for (; k < len && s[k] >= '0' && s[k] <= '9'; ++k) {
      any = true;
      mant = mant * 10 + static_cast<std::uint64_t>(s[k] - '0');
      if (mant > (1u << 24)) return false;  // beyond the integers a float holds exactly
    }
    if (!any) return false;
  }
  if (k != len) return false;
  float f = 0.0f;
  if (mant != 0) {
    // normalise to an odd significand; a float holds 24 bits of it
    while ((mant & 1u) == 0) {
      mant >>= 1;
      ++exp2;
    }
    int bits = 0;
    while (bits < 64 && (mant >> bits) != 0) ++bits;
    if (bits > 24) return false;
    const int lead = exp2 + bits - 1;  // exponent of the leading bit
    if (lead > 127 || exp2 < -149) return false;
    // assemble the bit pattern: normal or subnormal
    std::uint32_t pattern;
    if (lead >= -126) {
      const std::uint32_t frac = static_cast<std::uint32_t>(mant << (23 - (bits - 1))) & 0x7FFFFFu;
      pattern = (static_cast<std::uint32_t>(lead + 127) << 23) | frac;
    } else {
      pattern = static_cast<std::uint32_t>(mant << (exp2 + 149));
    }
    std::memcpy(&f, &pattern, sizeof f);
  }
  *out = neg ? -f : f;
  return true;
}

/// Splits line[0..len) at spaces and tabs into at most max_words words
/// (start and length of each); returns the number found, or max_words + 1
/// when there are more.
inline int split_words(const char* line, std::size_t len, const char** word, std::size_t* word_len, int max_words) {
  int n = 0;
  std::size_t k = 0;
  while (k < len) {
    while (k < len && (line[k] == ' ' || line[k] == '\t' || line[k] == '\r')) ++k;
    if (k == len) break;
    const std::size_t start = k;
    while (k < len && line[k] != ' ' && line[k] != '\t' && line[k] != '\r') ++k;
    if (n == max_words) return max_words + 1;
    word[n] = line + start;
    word_len[n] = k - start;
    ++n;
  }
  return n;
}

/// True when the word w[0..n) is the NUL-terminated s.
inline bool word_is(const char* w, std::size_t n, const char* s) { return std::strlen(s) == n && std::memcmp(w, s, n) == 0; }

}  // namespace evite::wire
