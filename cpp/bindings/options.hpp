// Named options crossing into C++ outside a field table (sensor_transform's
// space, ir_lookup's table, phase1_entropy's kind): a string from Python
// becomes an enum value, and an unknown one is refused as a field table's
// option is: "NAME must be one of a, b, c, got 'x'".
#pragma once

#include <pybind11/pybind11.h>

#include <string>

namespace evite::bindings {

/// The value of option E (named by option_name, counted by option_count) called `value`, or that ValueError.
template <class E>
E parse_option(const char* param, const std::string& value) {
  std::string accepted;
  for (int k = 0; k < option_count(E{}); ++k) {
    const char* n = option_name(static_cast<E>(k));
    if (value == n) return static_cast<E>(k);
    accepted += (k ? ", " : "") + std::string(n);
  }
  throw pybind11::value_error(std::string(param) + " must be one of " + accepted + ", got '" + value + "'");
}

}  // namespace evite::bindings
