// Shape checks of NumPy arrays crossing into C++: messages say what was expected and what came.
#pragma once

#include <pybind11/numpy.h>

#include <string>
#include <vector>

namespace evite::bindings {

/// "(3, 8)", "(7,)": an array's shape as Python prints it.
inline std::string shape_of(const pybind11::array& a) {
  std::string s = "(";
  for (pybind11::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// Refuses an array whose shape is not `want` (-1: any length on that axis), naming it.
inline void check_shape(const pybind11::array& a, const char* name, const std::vector<pybind11::ssize_t>& want,
                        const char* expected) {
  bool ok = a.ndim() == pybind11::ssize_t(want.size());
  for (size_t k = 0; ok && k < want.size(); ++k) ok = want[k] < 0 || a.shape(pybind11::ssize_t(k)) == want[k];
  if (!ok) throw pybind11::value_error(std::string(name) + " must have shape " + expected + ", got " + shape_of(a));
}

}  // namespace evite::bindings
