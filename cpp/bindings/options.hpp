// Named options crossing into C++: a string from Python becomes an enum
// value, and an unknown one is refused naming the parameter and the accepted
// values.
#pragma once

#include <pybind11/pybind11.h>

#include <cmath>
#include <string>

namespace evite::bindings {

/// The value of enum E (values 0..N-1, spelt by `name`) called `value`;
/// ValueError "param: unknown value 'x'; accepted: a, b, c" otherwise.
template <class E, int N>
E parse_option(const char* param, const std::string& value, const char* (*name)(E)) {
  std::string accepted;
  for (int k = 0; k < N; ++k) {
    const char* n = name(static_cast<E>(k));
    if (value == n) return static_cast<E>(k);
    accepted += (k ? ", " : "") + std::string(n);
  }
  throw pybind11::value_error(std::string(param) + ": unknown value '" + value + "'; accepted: " + accepted);
}

/// A coefficient that must be a finite number >= 0; ValueError naming `param` otherwise.
inline double non_negative(const char* param, double v) {
  if (!(v >= 0) || !std::isfinite(v))
    throw pybind11::value_error(std::string(param) + " must be a number >= 0, got " + std::to_string(v));
  return v;
}

}  // namespace evite::bindings
