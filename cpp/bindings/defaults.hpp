#pragma once
#include <pybind11/pybind11.h>
namespace evite::bindings {
/// Registers _core.defaults() and the tuples of accepted option values.
void bind_defaults(pybind11::module_& m);
}
