// _core.defaults(): the default of every C++ creation parameter that Python's
// configuration tree exposes, read from default-constructed structs, so that
// no default is typed twice.
#include "bindings/defaults.hpp"

#include <charconv>
#include <string>

#include "evite/controller/controller.hpp"
#include "sim/evaluation.hpp"
#include "sim/world.hpp"

namespace py = pybind11;

namespace evite::bindings {

namespace {

// a float as the shortest decimal that reads back to it (0.95f is 0.95, not 0.949999988)
double shortest(float f) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, f);
  return std::stod(std::string(buf, r.ptr));
}

py::dict defaults() {
  py::dict out;

  const sim::WorldDef w;
  py::dict world;
  world["time_step"] = w.time_step;
  world["motor_noise"] = w.motor_noise;
  world["ir_noise_scale"] = w.ir_noise_scale;
  out["world"] = world;

  const sim::RolloutDef r;
  py::dict rollout;
  rollout["epochs"] = r.epochs;
  rollout["steps"] = r.steps;
  out["rollout"] = rollout;

  const ctl::ControllerParams c;
  py::dict controller;
  controller["lambda"] = c.lambda;
  controller["mu"] = c.mu;
  controller["babble_threshold"] = c.babble_threshold;
  controller["sample_tries"] = c.sample_tries;
  controller["alpha"] = shortest(c.alpha);
  controller["curious_probability"] = shortest(c.curious_probability);
  out["controller"] = controller;
  return out;
}

}  // namespace

void bind_defaults(py::module_& m) {
  m.def("defaults", &defaults,
        "The defaults of the C++ creation parameters, {'world': ..., 'rollout': ..., 'controller': ...}.");
}

}  // namespace evite::bindings
