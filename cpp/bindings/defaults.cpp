// The C++ parameter structs as Python sees them, all from their field tables:
// _core.FIELDS (the descriptors), _core.defaults() (the defaults, so that
// Python never retypes one), _core.OPTIONS (every option's accepted values)
// and _core.check_params (the C++ checks, so that Python restates no range).
#include "bindings/defaults.hpp"

#include <pybind11/stl.h>

#include <string>

#include "bindings/controller.hpp"
#include "bindings/fields.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/host.hpp"
#include "evite/controller/table_fit.hpp"
#include "evite/robot/sensor_model.hpp"
#include "evolution/evaluation.hpp"
#include "sim/world.hpp"

namespace py = pybind11;
namespace ctl = evite::ctl;
using evite::evolution::RolloutDef;
using evite::evolution::ScoreDef;
using evite::sim::WorldOptions;

namespace evite::bindings {

namespace {

// the structs by the names Python gives them
struct Named {
  const char* name;
  fields::List list;
};
const Named kStructs[] = {
    {"world", fields::table_of<WorldOptions>()},
    {"rollout", fields::table_of<RolloutDef>()},
    {"score", fields::table_of<ScoreDef>()},
    {"controller", fields::table_of<ctl::ControllerParams>()},
};

// the refusal of values for one struct: each field's own range, then the rules its check adds
template <class S>
std::optional<Refusal> refused(const py::dict& values, std::optional<Refusal> (*rules)(const S&)) {
  S s;
  const Target t = target(&s);
  for (const auto& item : values) {
    const std::string key = py::str(item.first);
    const fields::Field* f = fields::find<S>(key.c_str());
    if (!f) return Refusal{key, "is not a field of this struct", true};
    if (auto r = assign(t, *f, item.second)) return r;
  }
  return rules ? rules(s) : std::nullopt;
}

std::optional<Refusal> controller_rules(const ctl::ControllerParams& p) {
  // the widest build of the host: as many action clusters as it holds
  return check_controller_params(p, static_cast<std::uint32_t>(ctl::HostController::kMaxActionClusters));
}

}  // namespace

void bind_defaults(py::module_& m) {
  py::dict described;
  for (const Named& s : kStructs) described[s.name] = describe(s.list);
  // the window lengths' range is this build's: their capacities (the table file holds up to 65535)
  const ctl::TableSizes cap = ctl::compiled_sizes<ctl::HostController>();
  for (const py::handle d : py::tuple(described["controller"])) {
    const std::string name = py::str(d["name"]);
    if (name == "lam" || name == "mu")
      d["range"] = ">= 1 and <= " + std::to_string(name == "lam" ? cap.lam : cap.mu) + " (this build's capacity)";
  }
  m.attr("FIELDS") = described;
  m.def("defaults", [] {
    py::dict d;
    for (const Named& s : kStructs) d[s.name] = defaults_of(s.list);
    return d;
  }, "The defaults of the C++ parameter structs, a fresh dict of dicts: world (WorldOptions), rollout\n"
     "(RolloutDef's own fields, phase-1 rollouts), score (ScoreDef, phase-1 scoring), controller (ControllerParams;\n"
     "babble_threshold 0 means lam). Options appear by name; OPTIONS lists their accepted values, FIELDS all.");
  py::dict options;
  for (const Named& s : kStructs)
    for (const fields::Field& f : s.list)
      if (f.kind == fields::Kind::Option) {
        py::tuple names(f.option_count);
        for (int k = 0; k < f.option_count; ++k) names[k] = f.option_name(k);
        options[f.name] = names;
      }
  m.attr("OPTIONS") = options;
  py::tuple model(robot::kSensorModelFieldCount);
  for (int k = 0; k < robot::kSensorModelFieldCount; ++k) model[k] = robot::kSensorModelFields[k];
  // the fields of evite/robot/sensor_model.hpp: one concept in every struct that holds them
  m.attr("SENSOR_MODEL") = model;
  m.def(
      "check_params",
      [](const std::string& name, const py::dict& values) -> py::object {
        std::optional<Refusal> r;
        if (name == "world") r = refused<WorldOptions>(values, nullptr);
        else if (name == "rollout") r = refused<RolloutDef>(values, nullptr);
        else if (name == "score") r = refused<ScoreDef>(values, nullptr);
        else if (name == "controller") r = refused<ctl::ControllerParams>(values, &controller_rules);
        else throw py::value_error("check_params: unknown struct '" + name + "'; structs: world, rollout, score, controller");
        if (!r) return py::none();
        return py::make_tuple(r->field, r->problem);
      },
      py::arg("struct"), py::arg("values"),
      "What the C++ checks of a struct (world, rollout, score, controller) refuse of some of its fields, the others\n"
      "at their defaults: None, or (field, problem) with a problem such as 'must be >= 0 and <= 1'. The controller's\n"
      "are checked for the host build with its most action clusters.");
}

}  // namespace evite::bindings
