// Python bindings of the EvITE controller (evite._core.Controller,
// evite._core.bench_controller); the module's main calls bind_controller.
#pragma once

#include <pybind11/pybind11.h>

/// Register the controller class and its functions on module m.
void bind_controller(pybind11::module_& m);
