// _core.defaults(): the default-constructed C++ parameter structs as a dict
// of dicts, so that Python never retypes a default; and the accepted values
// of every named option.
#include "bindings/defaults.hpp"

#include <pybind11/stl.h>

#include <cstdio>
#include <cstdlib>

#include "evite/controller/controller.hpp"
#include "evite/robot/ir.hpp"
#include "evolution/evaluation.hpp"
#include "sim/world.hpp"

namespace py = pybind11;
namespace ctl = evite::ctl;
namespace robot = evite::robot;
using namespace evite::sim;
using namespace evite::evolution;

namespace evite::bindings {

namespace {

// a float parameter as the shortest decimal that reads back as the same float (0.95f: 0.95)
double shortest(float v) {
  char buf[32];
  for (int digits = 6; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, double(v));
    if (std::strtof(buf, nullptr) == v) break;
  }
  return std::strtod(buf, nullptr);
}

// the names of an option's values 0..N-1
template <class E, int N>
py::tuple names(const char* (*name)(E)) {
  py::tuple t(N);
  for (int k = 0; k < N; ++k) t[k] = name(static_cast<E>(k));
  return t;
}

// the fields a world and a phase-1 rollout both have: its noise, IR table and contact model
template <class Def>
void world_fields(const Def& w, py::dict& d) {
  d["motor_noise"] = w.motor_noise;
  d["ir_noise_scale"] = w.ir_noise_scale;
  d["ir_table"] = robot::ir_table_name(w.ir_table);
  d["contact"] = contact_name(w.contact);
  d["wall_friction"] = w.wall_friction;
}

py::dict world_defaults() {
  const WorldDef w;
  py::dict d;
  d["time_step"] = w.time_step;
  d["velocity_iterations"] = w.velocity_iterations;
  d["position_iterations"] = w.position_iterations;
  world_fields(w, d);
  return d;
}

py::dict rollout_defaults() {
  const RolloutDef r;
  py::dict d;
  d["epochs"] = r.epochs;
  d["steps"] = r.steps;
  d["start_jitter_m"] = r.start_jitter_m;
  d["start_jitter_rad"] = r.start_jitter_rad;
  world_fields(r, d);
  return d;
}

py::dict score_defaults() {
  const ScoreDef s;
  py::dict d;
  d["sensor_space"] = robot::sensor_space_name(s.sensor_space);
  d["ir_table"] = robot::ir_table_name(s.ir_table);
  d["entropy"] = phase1_entropy_name(s.entropy);
  return d;
}

py::dict controller_defaults() {
  const ctl::ControllerParams p;
  py::dict d;
  d["lam"] = p.lambda;
  d["mu"] = p.mu;
  d["babble_threshold"] = p.babble_threshold;
  d["sample_tries"] = p.sample_tries;
  d["alpha"] = shortest(p.alpha);
  d["curious_probability"] = shortest(p.curious_probability);
  d["epsilon_sensor"] = shortest(p.epsilon_sensor);
  d["epsilon_motor"] = shortest(p.epsilon_motor);
  d["sensor_space"] = robot::sensor_space_name(p.sensor_space);
  d["ir_table"] = robot::ir_table_name(p.ir_table);
  d["babble_test"] = ctl::babble_test_name(p.babble_test);
  d["motor_vector"] = ctl::motor_vector_name(p.motor_vector);
  return d;
}

}  // namespace

void bind_defaults(py::module_& m) {
  m.def("defaults", [] {
    py::dict d;
    d["world"] = world_defaults();
    d["rollout"] = rollout_defaults();
    d["score"] = score_defaults();
    d["controller"] = controller_defaults();
    return d;
  }, "The defaults of the C++ parameter structs, a fresh dict of dicts: world (WorldDef), rollout\n"
     "(RolloutDef, phase-1 rollouts), score (ScoreDef, phase-1 scoring), controller (ControllerParams;\n"
     "babble_threshold 0 means lam). Named options appear by name; OPTIONS lists their accepted values.");
  py::dict options;
  options["sensor_space"] = names<robot::SensorSpace, robot::kSensorSpaceCount>(robot::sensor_space_name);
  options["ir_table"] = names<robot::IrTable, robot::kIrTableCount>(robot::ir_table_name);
  options["babble_test"] = names<ctl::BabbleTest, ctl::kBabbleTestCount>(ctl::babble_test_name);
  options["contact"] = names<Contact, kContactCount>(contact_name);
  options["entropy"] = names<Phase1Entropy, kPhase1EntropyCount>(phase1_entropy_name);
  options["motor_vector"] = names<ctl::MotorVector, ctl::kMotorVectorCount>(ctl::motor_vector_name);
  m.attr("OPTIONS") = options;
}

}  // namespace evite::bindings
