// Field tables as text, for the host (std::string): a field's range, its
// value, and the one message every check gives, "NAME must be RANGE, got
// VALUE". The simulator's and phase 1's checks throw it; the bindings raise
// it and hand the range to Python, which says it in `evite params`.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "evite/fields/field.hpp"

namespace evite::fields {

/// The shortest decimal that reads back as v (as a float for an F32 field: 0.95f is "0.95").
inline std::string number_text(double v, Kind kind = Kind::F64) {
  char buf[40];
  if (v == static_cast<double>(static_cast<long long>(v)) && v < 1e15 && v > -1e15) {  // a whole number as such
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
    return buf;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    const double back = std::strtod(buf, nullptr);
    if (kind == Kind::F32 ? static_cast<float>(back) == static_cast<float>(v) : back == v) break;
  }
  return buf;
}

/// The range a value must lie in: ">= 0 and <= 1", ">= 1", "> 0", "one of raw, distance, log"; then the rule
/// its struct's check adds, if any ("<= lam (...)").
inline std::string range_text(const Field& f) {
  std::string out;
  if (f.kind == Kind::Option) {
    out = "one of ";
    for (int k = 0; k < f.option_count; ++k) out += (k ? ", " : "") + std::string(f.option_name(k));
    return out;
  }
  const bool has_hi = f.range.hi < kUnbounded && !(f.kind == Kind::U32 && f.range.hi == 4294967295.0) &&
                      !(f.kind == Kind::I32 && f.range.hi == 2147483647.0);
  out = (f.range.above ? "> " : ">= ") + number_text(f.range.lo);
  if (has_hi) out += " and <= " + number_text(f.range.hi);
  if (f.range.rule) out += std::string(" and ") + f.range.rule;
  return out;
}

/// A value of the field as Python would write it: a number, or an option's name (its code if unknown).
inline std::string value_text(const Field& f, double v) {
  if (f.kind == Kind::Option) {
    const int code = static_cast<int>(v);
    return code >= 0 && code < f.option_count ? "'" + std::string(f.option_name(code)) + "'" : number_text(v);
  }
  return number_text(v, f.kind);
}

/// "NAME must be RANGE, got VALUE": what a check says of a field of s that it refuses.
inline std::string refusal(const Field& f, double v) {
  return std::string(f.name) + " must be " + range_text(f) + ", got " + value_text(f, v);
}

/// Throws std::invalid_argument (the refusal) for the first field of s out of its range.
template <class S>
void check_ranges(const S& s) {
  if (const Field* f = first_out_of_range(s)) throw std::invalid_argument(refusal(*f, get(&s, *f)));
}

}  // namespace evite::fields
