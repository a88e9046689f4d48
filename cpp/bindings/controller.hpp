// Python bindings of the EvITE controller (evite._core.Controller,
// evite._core.bench_controller, the table file's format); the module's main
// calls bind_controller.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <optional>

#include "bindings/fields.hpp"
#include "evite/controller/controller.hpp"

/// Register the controller class and its functions on module m.
void bind_controller(pybind11::module_& m);

/// What the host build's check refuses of p for n_a action clusters: a field beyond its range or its rule, or
/// lam or mu above the build's capacity ("must be <= 500 (this build's capacity)").
std::optional<evite::bindings::Refusal> check_controller_params(evite::ctl::ControllerParams p, std::uint32_t n_a);
