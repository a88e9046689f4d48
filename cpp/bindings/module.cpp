// evite._core: one module; each concept binds itself in its own file.
#include <pybind11/pybind11.h>

#include "bindings/controller.hpp"
#include "bindings/defaults.hpp"
#include "bindings/evolution.hpp"
#include "bindings/sim.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "evite's C++ core: simulator, controllers, entropy tables";
  evite::bindings::bind_sim(m);
  evite::bindings::bind_evolution(m);
  bind_controller(m);
  evite::bindings::bind_defaults(m);
}
