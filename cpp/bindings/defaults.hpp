#pragma once
#include <pybind11/pybind11.h>
namespace evite::bindings {
void bind_defaults(pybind11::module_& m);
}
