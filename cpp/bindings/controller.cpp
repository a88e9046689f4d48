// pybind11 bindings of the controller: type and shape checks, status to
// ValueError, GIL released in batch calls. No controller logic lives here.
#include <chrono>
#include <cstdint>
#include <algorithm>
#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings/arrays.hpp"
#include "bindings/controller.hpp"
#include "bindings/fields.hpp"
#include "bindings/options.hpp"
#include "evite/controller/benchmark.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/epuck2_capacities.hpp"
#include "evite/controller/host.hpp"
#include "evite/controller/table_file.hpp"
#include "evite/controller/table_fit.hpp"
#include "evite/fields/text.hpp"

namespace py = pybind11;
namespace ctl = evite::ctl;
using evite::bindings::parse_option;
using evite::bindings::shape_of;
namespace robot = evite::robot;

namespace {

// the instantiation Python uses: the host build (host.hpp), the one evite-controller runs
using PyController = ctl::HostController;
constexpr int kMaxS = PyController::kMaxSensorClusters;
constexpr int kMaxA = PyController::kMaxActionClusters;
constexpr int kLambda = PyController::kLambda;
constexpr int kMu = PyController::kMu;
// the benchmark's instantiation: n_s = 30, n_a = 16 fit exactly in the capacities a robot would compile

constexpr int kSD = PyController::kSensorDim;
constexpr int kMD = PyController::kMotorDim;

using FArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

[[noreturn]] void raise(ctl::Status s, const std::string& what) {
  throw py::value_error(what + ": " + ctl::status_name(s));
}

void check(ctl::Status s, const std::string& what) {
  if (s != ctl::Status::Ok) raise(s, what);
}

// a (rows, cols) float32 array, rows checked when rows >= 0
FArray matrix(const py::handle& obj, const char* name, py::ssize_t rows, py::ssize_t cols) {
  FArray a = FArray::ensure(obj);
  if (!a) throw py::value_error(std::string(name) + ": expected a float array");
  if (a.ndim() != 2 || a.shape(1) != cols || (rows >= 0 && a.shape(0) != rows))
    throw py::value_error(std::string(name) + ": expected shape (" + (rows >= 0 ? std::to_string(rows) : "n") +
                          ", " + std::to_string(cols) + "), got " + shape_of(a));
  return a;
}

FArray vector(const py::handle& obj, const char* name, py::ssize_t n) {
  FArray a = FArray::ensure(obj);
  if (!a) throw py::value_error(std::string(name) + ": expected a float array");
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(n) + ",), got " + shape_of(a));
  return a;
}

void check_state(const PyController& c, int i, const char* name) {
  if (i < 0 || i >= c.n_sensor_clusters())
    throw py::value_error(std::string(name) + " " + std::to_string(i) + " not in [0, " +
                          std::to_string(c.n_sensor_clusters()) + ")");
}
void check_action(const PyController& c, int j) {
  if (j < 0 || j >= c.n_action_clusters())
    throw py::value_error("action " + std::to_string(j) + " not in [0, " + std::to_string(c.n_action_clusters()) + ")");
}

// the indices of a (state[, action[, next state]]) call, each in range or a ValueError naming it
void check_indices(const PyController& c, int i) { check_state(c, i, "state"); }
void check_indices(const PyController& c, int i, int j) {
  check_indices(c, i);
  check_action(c, j);
}
void check_indices(const PyController& c, int i, int j, int k) {
  check_indices(c, i, j);
  check_state(c, k, "next state");
}

// a const member taking indices, as a Python method that checks them first: checked<&PyController::q>
template <auto Member, class = decltype(Member)>
struct Checked;
template <auto Member, class R, class... Index>
struct Checked<Member, R (PyController::*)(Index...) const> {
  static R call(const PyController& c, Index... index) {
    check_indices(c, index...);
    return (c.*Member)(index...);
  }
};
template <auto Member>
constexpr auto checked = &Checked<Member>::call;

// a (state, action) member over every pair, as an (n_s, n_a) array
template <class T, auto Member>
py::array_t<T> pair_matrix(const PyController& c) {
  py::array_t<T> out({c.n_sensor_clusters(), c.n_action_clusters()});
  for (int i = 0; i < c.n_sensor_clusters(); ++i)
    for (int j = 0; j < c.n_action_clusters(); ++j) out.mutable_at(i, j) = (c.*Member)(i, j);
  return out;
}

}  // namespace

std::optional<evite::bindings::Refusal> check_controller_params(ctl::ControllerParams p, std::uint32_t n_a) {
  const ctl::Outcome o = PyController::check_params(&p, n_a);
  if (o.ok()) return std::nullopt;
  if (o == ctl::Status::CapacityExceeded) {
    // lam or mu above the build's capacity (table_fit names the size and the limit)
    const ctl::TableExcess x = ctl::first_excess({0, 0, p.lam, p.mu}, ctl::compiled_sizes<PyController>());
    return evite::bindings::Refusal{o.field, "must be <= " + std::to_string(x.compiled) + " (this build's capacity)"};
  }
  const evite::fields::Field* f = evite::fields::find<ctl::ControllerParams>(o.field);
  return evite::bindings::Refusal{o.field, "must be " + evite::fields::range_text(*f)};
}

namespace {

std::unique_ptr<PyController> make_controller(const py::object& sensor_centres, const py::object& motor_centres,
                                              const py::object& box_lo, const py::object& box_hi, std::uint64_t seed,
                                              const py::kwargs& params) {
  FArray s = matrix(sensor_centres, "sensor_centres", -1, kSD);
  const py::ssize_t n_s = s.shape(0);
  FArray m = matrix(motor_centres, "motor_centres", -1, kMD);
  const py::ssize_t n_a = m.shape(0);
  FArray lo = matrix(box_lo, "box_lo", n_a, kMD);
  FArray hi = matrix(box_hi, "box_hi", n_a, kMD);
  if (n_s < 1 || n_s > kMaxS)
    throw py::value_error("sensor_centres: n_s = " + std::to_string(n_s) + " not in [1, " + std::to_string(kMaxS) + "]");
  if (n_a < 1 || n_a > kMaxA)
    throw py::value_error("motor_centres: n_a = " + std::to_string(n_a) + " not in [1, " + std::to_string(kMaxA) + "]");
  ctl::ControllerParams p;
  evite::bindings::set_from_kwargs(params, {evite::bindings::target(&p)}, "Controller");
  if (const auto r = check_controller_params(p, static_cast<std::uint32_t>(n_a))) {
    const evite::fields::Field* f = evite::fields::find<ctl::ControllerParams>(r->field.c_str());
    evite::bindings::raise_refusal(*r, "Controller", py::repr(evite::bindings::field_value(&p, *f)));
  }
  auto c = std::make_unique<PyController>(seed);
  check(c->configure(p, static_cast<int>(n_s), static_cast<int>(n_a), s.data(), m.data(), lo.data(), hi.data()).status,
        "Controller");
  return c;
}

// a refused table file's ValueError: "table: STATUS[: the parameter refused, or the size above the capacity]"
[[noreturn]] void refuse_table(const ctl::Outcome& o, const std::uint8_t* bytes, std::size_t n) {
  std::string why = std::string("table: ") + ctl::status_name(o.status);
  ctl::TableSizes needs;
  if (o == ctl::Status::TableTooLarge && ctl::table_sizes(bytes, n, &needs)) {
    const ctl::TableExcess x = ctl::first_excess(needs, ctl::compiled_sizes<PyController>());
    why += std::string(": the table needs ") + x.name + " = " + std::to_string(x.needed) + " > " +
           std::to_string(x.compiled) + ", this build's capacity";
  } else if (o == ctl::Status::TableBadVersion) {
    const std::uint32_t v = ctl::table::file_version(bytes, n);
    why += ": the file is format version " + std::to_string(v) + (v > ctl::table::kVersion ? ", newer than" : ", not one") +
           " this build reads (versions " + std::to_string(ctl::table::kVersion1) + " to " +
           std::to_string(ctl::table::kVersion) + ")";
  } else if (o.field) {
    // the file's own value of the parameter refused (a refused file changes nothing of c)
    const ctl::ControllerParams in_file = ctl::table::header_params(bytes);
    why += ": " + evite::bindings::refusal_text(&in_file, *evite::fields::find<ctl::ControllerParams>(o.field));
  }
  throw py::value_error(why);
}

// a table file's bytes into c (unchanged when refused)
void load_bytes(PyController* c, const py::bytes& data) {
  const std::string buf = data;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(buf.data());
  const ctl::Outcome o = ctl::load_table(c, bytes, buf.size());
  if (!o.ok()) refuse_table(o, bytes, buf.size());
}

py::dict mode_counts(const PyController& c) {
  py::dict d;
  d["babbling"] = c.mode_count(ctl::Mode::Babbling);
  d["curious"] = c.mode_count(ctl::Mode::Curious);
  d["exploratory"] = c.mode_count(ctl::Mode::Exploratory);
  return d;
}

double bench_controller(int n_s, int n_a, long steps, std::uint64_t seed) {
  // the host build itself: the controller the experiments and evite-controller run
  if (n_s < 1 || n_s > kMaxS)
    throw py::value_error("n_s = " + std::to_string(n_s) + " not in [1, " + std::to_string(kMaxS) + "]");
  if (n_a < 1 || n_a > kMaxA)
    throw py::value_error("n_a = " + std::to_string(n_a) + " not in [1, " + std::to_string(kMaxA) + "]");
  if (steps < 1) throw py::value_error("steps must be >= 1");
  auto c = std::make_unique<PyController>(seed);
  check(ctl::setup_benchmark(c.get(), n_s, n_a, seed), "bench_controller");
  double ns = 0.0;
  {
    py::gil_scoped_release release;
    auto now_ns = [] {
      return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            std::chrono::steady_clock::now().time_since_epoch())
                                            .count());
    };
    ns = ctl::time_steps(c.get(), steps, seed, now_ns, nullptr);
  }
  return ns;
}

// what the Python writer of table files takes from the C++ format (evite.tables.to_bytes): nothing of the format
// is typed again in Python
void bind_table_format(py::module_& m) {
  namespace table = ctl::table;
  py::dict header;
  header["version"] = static_cast<int>(table::kOffVersion);
  header["header_bytes"] = static_cast<int>(table::kOffHeaderBytes);
  header["file_bytes"] = static_cast<int>(table::kOffFileBytes);
  header["n_s"] = static_cast<int>(table::kOffNs);
  header["n_a"] = static_cast<int>(table::kOffNa);
  header["sensor_dim"] = static_cast<int>(table::kOffSensorDim);
  header["motor_dim"] = static_cast<int>(table::kOffMotorDim);
  // each section's little-endian type, in file order (docs/table-format.md)
  py::list sections;
  const std::pair<const char*, const char*> kinds[] = {
      {"sensor_centres", "<f4"}, {"motor_centres", "<f4"}, {"box_lo", "<f4"},   {"box_hi", "<f4"},
      {"window_sizes", "<u4"},   {"window_states", "<u2"}, {"mu_sizes", "<u4"}, {"mu_actions", "<u2"}};
  for (const auto& k : kinds) sections.append(py::make_tuple(k.first, k.second));
  py::dict f;
  f["magic"] = py::bytes(table::kMagic, sizeof table::kMagic);
  f["header_bytes"] = static_cast<int>(table::kHeaderBytes);
  f["header"] = header;
  f["sections"] = py::tuple(sections);
  m.attr("TABLE_FORMAT") = f;
  m.def(
      "table_layout",
      [](std::uint32_t n_s, std::uint32_t n_a, std::uint32_t lam, std::uint32_t mu) {
        const table::Layout l = table::layout(n_s, n_a, kSD, kMD, lam, mu);
        py::dict d;
        d["sensor_centres"] = l.sensor_centres;
        d["motor_centres"] = l.motor_centres;
        d["box_lo"] = l.box_lo;
        d["box_hi"] = l.box_hi;
        d["window_sizes"] = l.window_sizes;
        d["window_states"] = l.window_states;
        d["mu_sizes"] = l.mu_sizes;
        d["mu_actions"] = l.mu_actions;
        d["crc"] = l.crc;
        d["file_bytes"] = l.file_bytes;
        return d;
      },
      py::arg("n_s"), py::arg("n_a"), py::arg("lam"), py::arg("mu"),
      "Byte offsets of a table file's sections, its CRC and its size, for these sizes.");
  m.def(
      "table_version",
      [](const py::kwargs& params) {
        ctl::ControllerParams p;
        evite::bindings::set_from_kwargs(params, {evite::bindings::target(&p)}, "table_version");
        return table::version_of(p);
      },
      "The format version of a table file of these parameters (2 exactly when an option is not its default).");
  m.def(
      "check_table",
      [](const py::bytes& data) {
        const std::string buf = data;
        const auto* bytes = reinterpret_cast<const std::uint8_t*>(buf.data());
        const ctl::Outcome o = ctl::validate_table<PyController>(bytes, buf.size());
        if (!o.ok()) refuse_table(o, bytes, buf.size());
      },
      py::arg("data"),
      "Check table file bytes as the host build's reader does; ValueError 'table: STATUS[: what]' when refused.");
}

}  // namespace

void bind_controller(py::module_& m) {
  py::class_<PyController> cls(m, "Controller", R"doc(
The EvITE phase-2 controller (C++; the same code runs on the robot).

Capacities: n_s <= MAX_SENSOR_CLUSTERS (1280), n_a <= MAX_ACTION_CLUSTERS (32),
lam <= 500, mu <= 60; sensor vectors have 8 components (raw IR), motor
vectors 2 (wheel speeds, steps/s). Modes are 0 babbling, 1 curious,
2 exploratory.)doc");
  cls.attr("MAX_SENSOR_CLUSTERS") = kMaxS;
  cls.attr("MAX_ACTION_CLUSTERS") = kMaxA;
  cls.attr("MAX_LAMBDA") = kLambda;
  cls.attr("MAX_MU") = kMu;
  cls.attr("SENSOR_DIM") = kSD;
  cls.attr("MOTOR_DIM") = kMD;
  const ctl::ControllerParams def;
  cls.def(py::init(&make_controller), py::arg("sensor_centres"), py::arg("motor_centres"), py::arg("box_lo"),
          py::arg("box_hi"), py::kw_only(), py::arg("seed") = 0u,
          ("Configure from centres (n_s, 8), (n_a, 2) and sampling boxes (n_a, 2); empty tables. The keyword "
           "arguments are the controller's parameters (FIELDS['controller'], defaults()['controller']), each by its "
           "name:\n" + evite::bindings::parameter_list(evite::fields::table_of<ctl::ControllerParams>()) +
           "Sensor centres are in sensor_space, and every raw reading given to step, observe or learn_trajectory is "
           "transformed into it before the lookup.").c_str());
  cls.def_static(
      "from_table_bytes",
      [](py::bytes data, std::uint64_t seed) {
        auto c = std::make_unique<PyController>(seed);
        load_bytes(c.get(), data);
        return c;
      },
      py::arg("data"), py::kw_only(), py::arg("seed") = 0u, "A controller loaded from table file bytes.");
  cls.def(
      "load_table_bytes",
      [](PyController& c, py::bytes data) { load_bytes(&c, data); },
      py::arg("data"), "Replace discretisation and tables by a table file's; unchanged on error.");
  cls.def(
      "to_table_bytes",
      [](const PyController& c) {
        std::string out(ctl::table_bytes(c), '\0');
        std::size_t n = 0;
        check(ctl::save_table(c, reinterpret_cast<std::uint8_t*>(&out[0]), out.size(), &n), "to_table_bytes");
        return py::bytes(out.data(), n);
      },
      "The table file bytes (docs/table-format.md).");
  cls.def(
      "tables",
      [](const PyController& c) {
        if (c.n_sensor_clusters() == 0) check(ctl::Status::NotConfigured, "tables");
        const py::ssize_t n_s = c.n_sensor_clusters(), n_a = c.n_action_clusters();
        const ctl::ControllerParams& p = c.params();
        py::array_t<float> sc({n_s, static_cast<py::ssize_t>(kSD)}), mc({n_a, static_cast<py::ssize_t>(kMD)}),
            lo({n_a, static_cast<py::ssize_t>(kMD)}), hi({n_a, static_cast<py::ssize_t>(kMD)});
        for (py::ssize_t i = 0; i < n_s; ++i)
          for (int d = 0; d < kSD; ++d) sc.mutable_at(i, d) = c.sensor_centre(static_cast<int>(i))[d];
        for (py::ssize_t j = 0; j < n_a; ++j)
          for (int d = 0; d < kMD; ++d) {
            mc.mutable_at(j, d) = c.motor_centre(static_cast<int>(j))[d];
            lo.mutable_at(j, d) = c.box_lo(static_cast<int>(j))[d];
            hi.mutable_at(j, d) = c.box_hi(static_cast<int>(j))[d];
          }
        // windows oldest first, zero after their size, as the table file holds them
        py::array_t<std::uint32_t> sizes({n_s, n_a}), mu_sizes(n_s);
        py::array_t<std::uint16_t> states({n_s, n_a, static_cast<py::ssize_t>(p.lam)}),
            mu_actions({n_s, static_cast<py::ssize_t>(p.mu)});
        std::fill_n(states.mutable_data(), states.size(), std::uint16_t{0});
        std::fill_n(mu_actions.mutable_data(), mu_actions.size(), std::uint16_t{0});
        for (int i = 0; i < n_s; ++i) {
          for (int j = 0; j < n_a; ++j) {
            sizes.mutable_at(i, j) = static_cast<std::uint32_t>(c.window_size(i, j));
            for (int a = 0; a < c.window_size(i, j); ++a)
              states.mutable_at(i, j, a) = static_cast<std::uint16_t>(c.window_state(i, j, a));
          }
          mu_sizes.mutable_at(i) = static_cast<std::uint32_t>(c.mu_window_size(i));
          for (int a = 0; a < c.mu_window_size(i); ++a)
            mu_actions.mutable_at(i, a) = static_cast<std::uint16_t>(c.mu_window_action(i, a));
        }
        py::dict d;
        const std::pair<const char*, py::object> arrays[] = {
            {"sensor_centres", sc}, {"motor_centres", mc},   {"box_lo", lo},     {"box_hi", hi},
            {"window_sizes", sizes}, {"window_states", states}, {"mu_sizes", mu_sizes}, {"mu_actions", mu_actions}};
        for (const auto& [name, a] : arrays) d[name] = a;
        return d;
      },
      "The discretisation and the windows, as arrays (the params property holds the rest): sensor_centres "
      "(n_s, 8), motor_centres / box_lo / box_hi (n_a, 2) float32; window_sizes (n_s, n_a) and mu_sizes (n_s,) "
      "uint32; window_states (n_s, n_a, lam) and mu_actions (n_s, mu) uint16, oldest first, zero padded.");
  cls.def(
      "step",
      [](PyController& c, const py::object& sensors) {
        FArray s = vector(sensors, "sensors", kSD);
        py::array_t<float> motor(kMD);
        ctl::Decision d;
        check(c.step(s.data(), motor.mutable_data(), &d), "step");
        return py::make_tuple(motor, d.state, d.action, static_cast<int>(d.mode));
      },
      py::arg("sensors"), "One step: (motor (2,), state, action, mode).");
  cls.def(
      "step_many",
      [](PyController& c, const py::object& sensors) {
        FArray s = matrix(sensors, "sensors", -1, kSD);
        const py::ssize_t n = s.shape(0);
        py::array_t<float> motors({n, static_cast<py::ssize_t>(kMD)});
        py::array_t<std::int32_t> states(n), actions(n);
        py::array_t<std::uint8_t> modes(n);
        const float* in = s.data();
        float* out = motors.mutable_data();
        std::int32_t* st = states.mutable_data();
        std::int32_t* ac = actions.mutable_data();
        std::uint8_t* mo = modes.mutable_data();
        ctl::Status bad = ctl::Status::Ok;
        py::ssize_t at = 0;
        {
          py::gil_scoped_release release;
          for (; at < n; ++at) {
            ctl::Decision d;
            bad = c.step(in + at * kSD, out + at * kMD, &d);
            if (bad != ctl::Status::Ok) break;
            st[at] = d.state;
            ac[at] = d.action;
            mo[at] = static_cast<std::uint8_t>(d.mode);
          }
        }
        if (bad != ctl::Status::Ok) raise(bad, "step_many: row " + std::to_string(at));
        return py::make_tuple(motors, states, actions, modes);
      },
      py::arg("sensors"), "Steps over (T, 8) readings: (motors (T, 2), states, actions, modes).");
  cls.def(
      "learn_trajectory",
      [](PyController& c, const py::object& sensors, const py::object& motors) {
        FArray s = matrix(sensors, "sensors", -1, kSD);
        FArray m = matrix(motors, "motors", s.shape(0), kMD);
        ctl::Status st;
        {
          py::gil_scoped_release release;
          st = c.learn_trajectory(s.data(), m.data(), static_cast<std::size_t>(s.shape(0)));
        }
        check(st, "learn_trajectory");
      },
      py::arg("sensors"), py::arg("motors"),
      "Fill the tables from one recorded trajectory (T, 8), (T, 2); no transition crosses its ends.");
  cls.def(
      "add_transition",
      [](PyController& c, int i, int j, int k) {
        check_indices(c, i, j, k);
        check(c.add_transition(i, j, k), "add_transition");
      },
      py::arg("state"), py::arg("action"), py::arg("next_state"));
  cls.def("begin_epoch", &PyController::begin_epoch, "Forget the previous (state, action).");
  cls.def("reseed", &PyController::reseed, py::arg("seed"));
  cls.def("q", checked<&PyController::q>, py::arg("state"), py::arg("action"), "Q(i, j), entropy of S(i, j) in nats.");
  cls.def("score", checked<&PyController::score>, py::arg("state"), py::arg("action"),
          "The curious score (1 - alpha) Q(i, j) + alpha (1 - Pr(stay | i, j)) of action j in state i.");
  cls.def("stay_probability", checked<&PyController::stay_probability>, py::arg("state"), py::arg("action"));
  cls.def("window_size", checked<&PyController::window_size>, py::arg("state"), py::arg("action"));
  cls.def(
      "window_states",
      [](const PyController& c, int i, int j) {
        check_indices(c, i, j);
        py::array_t<std::int32_t> out(c.window_size(i, j));
        for (int a = 0; a < c.window_size(i, j); ++a) out.mutable_data()[a] = c.window_state(i, j, a);
        return out;
      },
      py::arg("state"), py::arg("action"), "S(i, j), oldest first.");
  cls.def("next_state_count", checked<&PyController::next_state_count>, py::arg("state"), py::arg("action"),
          py::arg("next_state"));
  cls.def("q_matrix", &pair_matrix<float, &PyController::q>);
  cls.def("stay_matrix", &pair_matrix<float, &PyController::stay_probability>);
  cls.def("window_sizes", &pair_matrix<std::int32_t, &PyController::window_size>);
  cls.def("babbling", checked<&PyController::babbling>, py::arg("state"));
  cls.def("mode_counts", &mode_counts, "Steps per mode since configure / load.");
  cls.def(
      "classify_sensor", [](const PyController& c, const py::object& v) { return c.classify_sensor(vector(v, "sensors", kSD).data()); },
      py::arg("sensors"));
  cls.def(
      "classify_motor", [](const PyController& c, const py::object& v) { return c.classify_motor(vector(v, "motor", kMD).data()); },
      py::arg("motor"));
  cls.def_property_readonly("n_sensor_clusters", &PyController::n_sensor_clusters);
  cls.def_property_readonly("n_action_clusters", &PyController::n_action_clusters);
  cls.def_property_readonly("steps", &PyController::steps);
  cls.def_property_readonly(
      "params", [](const PyController& c) { return evite::bindings::as_dict(c.params()); },
      "The parameters, by the names of the keyword arguments (babble_threshold as configured: 0 became lam).");

  m.attr("CONTROLLER_MODES") = py::make_tuple("babbling", "curious", "exploratory");
  m.def(
      "sensor_transform",
      [](const py::object& raw, const std::string& space, const std::string& ir_table) {
        FArray a = matrix(raw, "raw", -1, robot::kNumIR);
        const auto sp = parse_option<robot::SensorSpace>("space", space);
        const auto tb = parse_option<robot::IrTable>("ir_table", ir_table);
        py::array_t<float> out({a.shape(0), static_cast<py::ssize_t>(robot::kNumIR)});
        const float* in = a.data();
        float* o = out.mutable_data();
        const long n = static_cast<long>(a.shape(0)) * robot::kNumIR;
        {
          py::gil_scoped_release release;
          robot::sensor_transform(sp, tb, in, o, n);
        }
        return out;
      },
      py::arg("raw"), py::kw_only(), py::arg("space"), py::arg("ir_table") = robot::option_name(def.ir_table),
      "Raw IR readings (N, 8) in a sensor space, float32 (N, 8): 'raw' as they are, 'distance' "
      "4095 (1 - d / 0.07) with d the distance on ir_table's noise-free curve, 'log' 4095 ln(1 + raw) / ln(4096).");
  m.attr("TABLE_FORMAT_VERSION") = ctl::table::kVersion;
  // evite/controller/epuck2_capacities.hpp, for evite.target.EPUCK2
  m.attr("EPUCK2") = py::make_tuple(EVITE_EPUCK2_MAX_S, EVITE_EPUCK2_MAX_A, EVITE_EPUCK2_LAMBDA, EVITE_EPUCK2_MU);
  bind_table_format(m);
  m.def("bench_controller", &bench_controller, py::arg("n_s") = 30, py::arg("n_a") = 16, py::arg("steps") = 1000000L,
        py::arg("seed") = 0u, "Nanoseconds per controller step (decide + update), GIL released.");
}
