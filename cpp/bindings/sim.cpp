// Bindings of the simulator: arenas, worlds, coverage, controllers, the batch runner.
#include "bindings/sim.hpp"

#include "bindings/arrays.hpp"
#include "bindings/fields.hpp"
#include "bindings/options.hpp"
#include "bindings/py_controller.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "evite/controller/host.hpp"
#include "sim/arena.hpp"
#include "sim/bench.hpp"
#include "sim/box2d_clock.hpp"
#include "sim/coverage.hpp"
#include "driver/evite_driver.hpp"
#include "sim/robot_controller.hpp"
#include "sim/runner.hpp"
#include "sim/world.hpp"

namespace py = pybind11;
namespace robot = evite::robot;
using namespace evite::sim;

namespace evite::bindings {

namespace {

template <typename T>
py::array_t<T> copy_grid(const std::vector<T>& v, int n) {
  py::array_t<T> a({n, n});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> walls_array(const Arena& a) {
  py::array_t<double> w({py::ssize_t(a.walls.size()), py::ssize_t(4)});
  auto m = w.mutable_unchecked<2>();
  for (size_t k = 0; k < a.walls.size(); ++k) {
    m(k, 0) = a.walls[k].x1;
    m(k, 1) = a.walls[k].y1;
    m(k, 2) = a.walls[k].x2;
    m(k, 3) = a.walls[k].y2;
  }
  return w;
}

// a world's creation parameters: the seed and the options (the control step among them) the keyword arguments name
WorldDef make_def(uint64_t seed, const py::kwargs& world) {
  WorldDef d;
  d.seed = seed;
  set_from_kwargs(world, {target(&d.world)}, "");
  return d;
}

// run E epochs of one robot with a C++ controller; the GIL is released for the loop, taken back only to call
// on_epoch (when not None) after each epoch
// with n_states, n_actions > 0, the controller's decisions are tallied per (state, action) over the whole run,
// and with rows too a record keeps each step's Q and stay rows; a record keeps the epochs from record_from on; the
// other keyword arguments are the world's options
py::dict simulate(const Arena& arena, RobotController& controller, int epochs, int steps, uint64_t seed, bool record,
                  int record_from, int snapshot_epoch, const py::object& on_epoch, int n_states, int n_actions,
                  bool with_rows, const py::kwargs& world_options) {
  if (epochs < 0) throw py::value_error("epochs must be >= 0, got " + std::to_string(epochs));
  if (steps < 0) throw py::value_error("steps must be >= 0, got " + std::to_string(steps));
  if (snapshot_epoch < 0) throw py::value_error("snapshot_epoch must be >= 0, got " + std::to_string(snapshot_epoch));
  if (record_from < 0 || record_from > epochs)
    throw py::value_error("record_from must be in [0, epochs = " + std::to_string(epochs) + "], got " +
                          std::to_string(record_from));
  World world(arena, make_def(seed, world_options));
  const int robot = world.add_robot();
  Coverage coverage(arena);
  // the coverage counts of every measure, one array each, named as the dict names them
  constexpr int kCounts = 9;
  static constexpr const char* count_names[kCounts] = {"p1", "p2", "p1_centre", "p2_centre", "p1_run", "p2_run",
                                                       "p2_run_epochs", "p1_run_centre", "p2_run_centre"};
  static constexpr int EpochStats::*count_members[kCounts] = {
      &EpochStats::p1, &EpochStats::p2, &EpochStats::p1_centre, &EpochStats::p2_centre, &EpochStats::p1_run,
      &EpochStats::p2_run, &EpochStats::p2_run_epochs, &EpochStats::p1_run_centre, &EpochStats::p2_run_centre};
  std::vector<py::array_t<int32_t>> counts;
  std::vector<int32_t*> count_data;
  for (int k = 0; k < kCounts; ++k) {
    counts.emplace_back(epochs);
    count_data.push_back(counts.back().mutable_data());
  }
  py::array_t<int64_t> collisions(epochs), free_steps(epochs);
  py::array_t<int64_t> modes({epochs, kNumModes});
  py::array_t<double> path(epochs), net(epochs);
  std::vector<uint32_t> snapshot;
  py::array_t<float> sensors, motors, poses, rays, scores, q_rows, stay_rows;
  py::array_t<int32_t> decisions, so_far;
  const bool rows = with_rows && n_states > 0 && n_actions > 0;
  py::array_t<int64_t> tally({std::max(n_states, 0), std::max(n_actions, 0)});
  std::fill_n(tally.mutable_data(), size_t(tally.size()), int64_t(0));
  Recording rec;
  if (n_states > 0 && n_actions > 0) rec.tally = DecisionTally{tally.mutable_data(), n_states, n_actions};
  const int kept = epochs - record_from;
  if (record) {
    sensors = py::array_t<float>({kept, steps, epuck::kNumIR});
    motors = py::array_t<float>({kept, steps, 2});
    poses = py::array_t<float>({kept, steps, 3});
    rays = py::array_t<float>({kept, steps, epuck::kNumIR});
    decisions = py::array_t<int32_t>({kept, steps, 3});
    scores = py::array_t<float>({kept, steps});
    so_far = py::array_t<int32_t>({kept, steps, 3});
    if (rows) {
      q_rows = py::array_t<float>({kept, steps, n_actions});
      stay_rows = py::array_t<float>({kept, steps, n_actions});
      std::fill_n(q_rows.mutable_data(), size_t(q_rows.size()), 0.0f);
      std::fill_n(stay_rows.mutable_data(), size_t(stay_rows.size()), 0.0f);
    }
  }
  float* sp = record ? sensors.mutable_data() : nullptr;
  float* mp = record ? motors.mutable_data() : nullptr;
  float* pp = record ? poses.mutable_data() : nullptr;
  float* rp = record ? rays.mutable_data() : nullptr;
  int32_t* dp = record ? decisions.mutable_data() : nullptr;
  float* scp = record ? scores.mutable_data() : nullptr;
  int32_t* sfp = record ? so_far.mutable_data() : nullptr;
  float* qp = record && rows ? q_rows.mutable_data() : nullptr;
  float* stp = record && rows ? stay_rows.mutable_data() : nullptr;
  double* pathp = path.mutable_data();
  double* netp = net.mutable_data();
  int64_t* freep = free_steps.mutable_data();
  int64_t* cp = collisions.mutable_data();
  int64_t* mop = modes.mutable_data();
  {
    py::gil_scoped_release release;
    for (int e = 0; e < epochs; ++e) {
      const size_t off = size_t(e - record_from) * steps;
      const bool kept_epoch = record && e >= record_from;
      if (kept_epoch) {
        rec.sensors = sp + off * epuck::kNumIR;
        rec.motors = mp + off * 2;
        rec.poses = pp + off * 3;
        rec.rays = rp + off * epuck::kNumIR;
        rec.decisions = dp + off * 3;
        rec.scores = scp + off;
        rec.counts = sfp + off * 3;
        if (rows) {
          rec.q_rows = qp + off * n_actions;
          rec.stay_rows = stp + off * n_actions;
          rec.row_width = n_actions;
        }
      }
      const EpochStats s = run_epoch(world, robot, controller, steps, &coverage, rec);
      for (int k = 0; k < kCounts; ++k) count_data[k][e] = s.*count_members[k];
      cp[e] = s.collisions;
      pathp[e] = s.path_m;
      netp[e] = s.windows > 0 ? s.net_m / s.windows : 0.0;
      freep[e] = s.free_steps;
      for (int k = 0; k < kNumModes; ++k) mop[e * kNumModes + k] = s.modes[k];
      if (e + 1 == snapshot_epoch) snapshot = coverage.cumulative_visits();
      if (!on_epoch.is_none()) {
        py::gil_scoped_acquire gil;
        on_epoch();
      }
    }
  }
  py::dict out;
  for (int k = 0; k < kCounts; ++k) out[count_names[k]] = counts[k];
  out["collisions"] = collisions;
  out["modes"] = modes;
  out["path_m"] = path;
  out["net_m"] = net;
  out["free_steps"] = free_steps;
  if (n_states > 0 && n_actions > 0) out["decisions"] = tally;
  out["cumulative"] = copy_grid(coverage.cumulative_visits(), coverage.grid());
  if (snapshot_epoch > 0)
    out["cumulative_snapshot"] = copy_grid(snapshot.empty() ? coverage.cumulative_visits() : snapshot, coverage.grid());
  if (record) {
    out["sensors"] = sensors;
    out["motors"] = motors;
    out["poses"] = poses;
    out["rays"] = rays;
    out["decision_steps"] = decisions;
    out["scores"] = scores;
    out["so_far"] = so_far;
    if (rows) {
      out["q_rows"] = q_rows;
      out["stay_rows"] = stay_rows;
    }
  }
  return out;
}

// simulate's overload f, with the arguments every overload takes (the world's options come as keyword arguments)
template <class F>
void def_simulate(py::module_& m, F f, const char* doc) {
  m.def("simulate", f, py::arg("arena"), py::arg("controller"), py::kw_only(), py::arg("epochs"), py::arg("steps"),
        py::arg("seed"), py::arg("record") = false, py::arg("record_from") = 0, py::arg("snapshot_epoch") = 0,
        py::arg("on_epoch") = py::none(), doc);
}

// nanoseconds per control step of a controller as the runner calls it (act, then last_decision), without the GIL
// (a Python controller's trampoline takes it at each call), over `steps` readings taken in turn from (n, 8) ones
double time_steps(RobotController& controller, const py::array_t<float, py::array::c_style | py::array::forcecast>& ir,
                  int64_t steps) {
  check_shape(ir, "readings", {-1, epuck::kNumIR}, "(n, 8)");
  const int64_t n = ir.shape(0);
  if (n < 1 || steps < 1) throw py::value_error("bench_steps needs readings and steps >= 1");
  const float* in = ir.data();
  float wheels[2];
  int64_t sink = 0;
  py::gil_scoped_release release;
  controller.begin_epoch();
  const auto t0 = std::chrono::steady_clock::now();
  for (int64_t k = 0; k < steps; ++k) {
    controller.act(in + (k % n) * epuck::kNumIR, wheels);
    sink += controller.last_decision().action;
  }
  const auto t1 = std::chrono::steady_clock::now();
  (void)sink;
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / double(steps);
}

py::dict bench_dict(const BenchResult& r) {
  py::dict d;
  d["robot_steps"] = r.robot_steps;
  d["seconds"] = r.seconds;
  d["steps_per_s"] = r.steps_per_s();
  return d;
}

}  // namespace

void bind_sim(py::module_& m) {
  // errors: a bad arena file is a ValueError naming the file, line and key
  py::register_exception<ArenaError>(m, "ArenaError", PyExc_ValueError);

  py::class_<Pose>(m, "Pose", "A planar pose: x, y in metres, theta in radians.")
      .def(py::init<double, double, double>(), py::arg("x") = 0.0, py::arg("y") = 0.0, py::arg("theta") = 0.0)
      .def_readwrite("x", &Pose::x)
      .def_readwrite("y", &Pose::y)
      .def_readwrite("theta", &Pose::theta)
      .def("__repr__", [](const Pose& p) {
        return "Pose(x=" + std::to_string(p.x) + ", y=" + std::to_string(p.y) + ", theta=" + std::to_string(p.theta) + ")";
      });

  py::class_<Arena>(m, "Arena", "An arena: walls, bounds, start pose and coverage grid.")
      .def_readonly("name", &Arena::name)
      .def_readonly("source", &Arena::source)
      .def_readonly("start", &Arena::start)
      .def_readonly("grid", &Arena::grid)
      .def_property_readonly("bounds", [](const Arena& a) { return py::make_tuple(a.xmin, a.ymin, a.xmax, a.ymax); })
      .def_property_readonly("square_side", &Arena::square_side)
      .def_property_readonly("walls", &walls_array, "walls as an (N, 4) array of x1, y1, x2, y2 in metres")
      .def("distance_to_walls", [](const Arena& a, double x, double y) { return distance_to_walls(a, x, y); })
      .def("__repr__", [](const Arena& a) { return "Arena('" + a.name + "', " + std::to_string(a.walls.size()) + " walls)"; });

  m.def("load_arena", &load_arena, py::arg("path"), "Reads an arena file; raises ArenaError naming the file, line and key.");
  m.def("parse_arena", &parse_arena, py::arg("text"), py::arg("source") = "<string>");
  m.def("distance_field", [](const Arena& a, py::array_t<double, py::array::c_style | py::array::forcecast> xs,
                             py::array_t<double, py::array::c_style | py::array::forcecast> ys, double cap) {
    if (xs.ndim() != 1 || ys.ndim() != 1) throw std::invalid_argument("xs and ys must be 1-D arrays of ascending cell centres");
    py::array_t<double> out({ys.shape(0), xs.shape(0)});
    double* o = out.mutable_data();
    const double *x = xs.data(), *y = ys.data();
    const size_t nx = size_t(xs.shape(0)), ny = size_t(ys.shape(0));
    {
      py::gil_scoped_release release;
      distance_field(a, x, nx, y, ny, cap, o);
    }
    return out;
  }, py::arg("arena"), py::arg("xs"), py::arg("ys"), py::arg("cap"),
        "Distance (m) from each cell centre (xs[i], ys[j]) to the nearest wall, (len(ys), len(xs)), capped at cap.");
  m.attr("ARENA_FORMAT_VERSION") = kArenaFormatVersion;
  m.attr("MAX_ARENA_SIDE") = kMaxArenaSide;
  m.attr("MAX_WALLS") = kMaxWalls;
  m.attr("MAX_WALL_PAIRS") = kMaxWallPairs;
  m.attr("BODY_RADIUS") = epuck::kBodyRadius;
  m.attr("CONTROL_STEP") = epuck::kControlStep;
  m.attr("MAX_SPEED") = epuck::kMaxSpeed;
  m.attr("NUM_IR") = epuck::kNumIR;
  m.attr("AXLE_LENGTH") = epuck::kAxleLength;
  m.attr("WHEEL_RADIUS") = epuck::kWheelRadius;
  m.attr("IR_RANGE") = epuck::kIRRange;
  m.attr("IR_MAX_VALUE") = epuck::kIRMaxValue;
  // each IR sensor's mounting in the robot frame: x, y (m, +x forward, +y left), ray angle (degrees from +x)
  py::list mounts;
  for (const epuck::IRMount& s : epuck::kIRMounts) mounts.append(py::make_tuple(s.x, s.y, s.angle));
  m.attr("IR_MOUNTS") = py::tuple(mounts);
  const WorldOptions defaults;
  m.def("ir_lookup", [](double d, const std::string& ir_table) {
    double v, f;
    robot::ir_lookup(robot::ir_curve(parse_option<robot::IrTable>("ir_table", ir_table)), d, &v, &f);
    return py::make_tuple(v, f);
  }, py::arg("distance"), py::kw_only(), py::arg("ir_table") = robot::option_name(defaults.ir_table),
     "Noise-free IR value and noise fraction at a distance (m) along the ray, in table ir_table.");

  py::class_<World>(m, "World", "A Box2D world of an arena's walls and e-pucks (per-step API).")
      .def(py::init([](const Arena& arena, uint64_t seed, const py::kwargs& world) {
             return std::make_unique<World>(arena, make_def(seed, world));
           }),
           py::arg("arena"), py::kw_only(), py::arg("seed"), py::keep_alive<1, 2>(),
           ("The other keyword arguments are the world's options (FIELDS['world']), each by its name:\n" +
            parameter_list(fields::table_of<WorldOptions>()))
               .c_str())
      .def("add_robot", py::overload_cast<const Pose&>(&World::add_robot), py::arg("pose"))
      .def("add_robot", py::overload_cast<>(&World::add_robot))
      .def_property_readonly("num_robots", &World::num_robots)
      .def("reset_robot", &World::reset_robot, py::arg("robot"), py::arg("pose"))
      .def("set_wheels", &World::set_wheels, py::arg("robot"), py::arg("left"), py::arg("right"))
      .def("sense", [](World& w, int robot) {
        py::array_t<float> a(epuck::kNumIR);  // World::sense checks the index
        w.sense(robot, a.mutable_data());
        return a;
      }, py::arg("robot"))
      .def("ray_distances", &World::ray_distances, py::arg("robot"))
      .def("step", &World::step)
      .def("pose", &World::pose, py::arg("robot"))
      .def("in_contact", &World::in_contact, py::arg("robot"))
      .def("collisions", &World::collisions, py::arg("robot"))
      .def_property_readonly("steps", &World::steps);

  py::class_<Coverage>(m, "Coverage", "Per-epoch p1/p2 and a cumulative visit map (docs/model.md).")
      .def(py::init<const Arena&, double>(), py::arg("arena"), py::arg("radius") = epuck::kBodyRadius)
      .def("begin_epoch", &Coverage::begin_epoch, py::arg("x"), py::arg("y"))
      .def("update", &Coverage::update, py::arg("x"), py::arg("y"))
      .def_property_readonly("p1", &Coverage::p1)
      .def_property_readonly("p2", &Coverage::p2)
      .def_property_readonly("p1_centre", &Coverage::p1_centre)
      .def_property_readonly("p2_centre", &Coverage::p2_centre)
      .def_property_readonly("p1_run", &Coverage::p1_run)
      .def_property_readonly("p2_run", &Coverage::p2_run)
      .def_property_readonly("p2_run_epochs", &Coverage::p2_run_epochs)
      .def_property_readonly("p1_run_centre", &Coverage::p1_run_centre)
      .def_property_readonly("p2_run_centre", &Coverage::p2_run_centre)
      .def_property_readonly("grid", &Coverage::grid)
      .def_property_readonly("epoch_visits", [](const Coverage& c) { return copy_grid(c.epoch_visits(), c.grid()); })
      .def_property_readonly("cumulative_visits", [](const Coverage& c) { return copy_grid(c.cumulative_visits(), c.grid()); })
      .def("clear_cumulative", &Coverage::clear_cumulative);

  py::register_exception<WheelsError>(m, "WheelsError", PyExc_ValueError);
  py::class_<RobotController, PyRobotController>(m, "RobotController", R"doc(
A controller that the batch runner can drive: one of the C++ controllers, or a Python subclass.

A Python subclass calls RobotController.__init__(self) and defines act(ir): ir is (8,) float32 raw IR
values in [0, 4095]; it returns the wheel speeds (left, right), each finite and in [-1000, 1000]
steps/s (WheelsError, a ValueError, otherwise). It may define begin_epoch() (the robot is back at its
start pose), last_decision() -> (mode, state, action[, score]) or None, and decision_space() ->
(n_states, n_actions), the sizes of what last_decision() names (docs/plugins.md).)doc")
      .def(py::init<>())
      .def("act", [](RobotController& c, py::array_t<float, py::array::c_style | py::array::forcecast> ir) {
        check_shape(ir, "ir", {epuck::kNumIR}, "(8,)");
        py::array_t<float> out(2);
        c.act(ir.data(), out.mutable_data());
        return out;
      }, py::arg("ir"))
      .def("begin_epoch", &RobotController::begin_epoch)
      .def("last_decision", [](const RobotController& c) -> py::object {
        const StepDecision d = c.last_decision();
        if (d.mode < 0 && d.state < 0 && d.action < 0) return py::none();
        return py::make_tuple(d.mode, d.state, d.action, d.score);
      }, "What the last act() decided: (mode, state, action, score), or None (-1 where it has none).")
      .def("decision_space", [](const RobotController& c) {
        const DecisionSpace s = c.decision_space();
        return py::make_tuple(s.n_states, s.n_actions);
      }, "(n_states, n_actions): the sizes of what last_decision() names; (0, 0) for none.");
  py::class_<BraitenbergController, RobotController>(m, "BraitenbergController")
      .def(py::init<float>(), py::arg("cruise") = 600.0f);
  py::class_<RandomController, RobotController>(m, "RandomController",
                                                "Random actions: each wheel uniform in [-1000, 1000] steps/s, a new "
                                                "draw every `hold` steps, from its own seeded generator.")
      .def(py::init<uint64_t, int>(), py::kw_only(), py::arg("seed"), py::arg("hold") = 1);

  def_simulate(m, [](const Arena& arena, RobotController& controller, int epochs, int steps, uint64_t seed,
                     bool record, int record_from, int snapshot_epoch, const py::object& on_epoch,
                     const py::kwargs& world) {
    // a controller that names states and actions (a Python one may) has its decisions tallied
    const DecisionSpace space = controller.decision_space();
    return simulate(arena, controller, epochs, steps, seed, record, record_from, snapshot_epoch, on_epoch,
                    space.n_states, space.n_actions, false, world);
  },
        "Runs `epochs` epochs of `steps` steps of one robot driven by a C++ controller, without the GIL.\n"
        "Returns a dict: p1, p2 (squares whose centres the disk covered, once / twice in the epoch),\n"
        "p1_centre, p2_centre (squares the robot's centre entered once / twice in the epoch), p1_run,\n"
        "p2_run (squares the disk visited once / twice since the run began, at each epoch's end),\n"
        "p2_run_epochs (squares the disk visited in at least two epochs since the run began),\n"
        "p1_run_centre, p2_run_centre (squares the centre entered once / twice since the run began),\n"
        "collisions (epochs,), modes (epochs, 3) steps per mode (babbling,\n"
        "curious, exploratory; zero for controllers without modes), cumulative (grid, grid) visits;\n"
        "path_m (epochs,) the centre's path length, net_m (epochs,) its mean net displacement per\n"
        "100-step window, free_steps (epochs,) steps whose rays met nothing within the IR range;\n"
        "with snapshot_epoch=K > 0, cumulative_snapshot: the visits after the first K epochs (all, if\n"
        "fewer ran); with record=True, sensors (epochs, steps, 8), motors (epochs, steps, 2), poses (epochs, steps, 3),\n"
        "rays (epochs, steps, 8) the noise-free ray distances (m), decision_steps (epochs, steps, 3) the\n"
        "controller's mode, state and action (-1 where it has none), scores (epochs, steps) the curious score\n"
        "and so_far (epochs, steps, 3) the epoch's p1, p2 and collisions after each step; record_from=K keeps\n"
        "those of the epochs from K on (epochs - K of them), the run unchanged.\n"
        "The other keyword arguments are the world's options, as World takes them. on_epoch, when given, is\n"
        "called with no arguments after each epoch (a progress bar's update); it does not change the run.\n"
        "A controller whose decision_space() is (n_s, n_a) with both > 0 also gives decisions (n_s, n_a): the\n"
        "steps at which its last_decision() named state i and action j, over the whole run.");

  def_simulate(m, [](const Arena& arena, ctl::HostController& controller, int epochs, int steps, uint64_t seed,
                     bool record, int record_from, int snapshot_epoch, const py::object& on_epoch,
                     const py::kwargs& world) {
    evite::driver::EviteDriver<ctl::HostController> driver(controller);
    py::dict out = simulate(arena, driver, epochs, steps, seed, record, record_from, snapshot_epoch, on_epoch,
                            controller.n_sensor_clusters(), controller.n_action_clusters(), true, world);
    if (driver.status() != ctl::Status::Ok)
      throw py::value_error(std::string("the EvITE controller failed during the run: ") + ctl::status_name(driver.status()));
    return out;
  },
     "The same, driven by an EvITE Controller, which goes on learning across epochs; the dict also holds\n"
     "decisions (n_s, n_a): the steps at which the controller chose action j in state i, over the whole run;\n"
     "with record=True, q_rows and stay_rows (epochs, steps, n_a): Q(i, j) and Pr(stay | i, j) of each step's\n"
     "state i, as the controller read them when it chose.");
  m.def("controller_seed", &ctl::controller_seed, py::arg("run_seed"),
        "The EvITE controller's seed for a run seed (the world takes the run seed itself).");

  m.def("scatter_poses", &scatter_poses, py::arg("arena"), py::arg("n"), py::arg("seed"), py::arg("clearance") = 0.005);
  m.def("bench_sim", [](const Arena& a, int64_t steps, int robots, uint64_t seed) {
    BenchResult r;
    {
      py::gil_scoped_release release;
      r = bench_sim(a, steps, robots, seed);
    }
    return bench_dict(r);
  }, py::arg("arena"), py::arg("steps"), py::arg("robots"), py::arg("seed"));
  m.def("bench_steps", &time_steps, py::arg("controller"), py::arg("readings"), py::arg("steps"),
        "Nanoseconds per control step of a controller as the batch runner calls it (act, then last_decision), the\n"
        "GIL released: a Python controller's calls take it, as in a run. readings (n, 8) raw IR, used in turn.");
  m.def("bench_steps", [](ctl::HostController& c, const py::array_t<float, py::array::c_style | py::array::forcecast>& ir,
                          int64_t steps) {
    evite::driver::EviteDriver<ctl::HostController> driver(c);
    const double ns = time_steps(driver, ir, steps);
    if (driver.status() != ctl::Status::Ok)
      throw py::value_error(std::string("the EvITE controller failed: ") + ctl::status_name(driver.status()));
    return ns;
  }, py::arg("controller"), py::arg("readings"), py::arg("steps"), "The same, of an EvITE Controller.");
  m.def("bench_raw_box2d", [](const Arena& a, int64_t steps) {
    BenchResult r;
    {
      py::gil_scoped_release release;
      r = bench_raw_box2d(a, steps);
    }
    return bench_dict(r);
  }, py::arg("arena"), py::arg("steps"));
  m.def("bench_floor", [](const Arena& a, int64_t steps) {
    BenchResult r;
    {
      py::gil_scoped_release release;
      r = bench_floor(a, steps);
    }
    return bench_dict(r);
  }, py::arg("arena"), py::arg("steps"),
     "The cost floor: one disk's rays, kinematics and wall push-out in plain float code, no Box2D.");
  m.def("box2d_clock_is_off", &box2d_clock_is_off,
        "True when this build replaces Box2D's profiling clock by one that reads 0 ms (the default).");
  m.def("box2d_profile_probe_ms", &box2d_profile_probe_ms,
        "b2World::GetProfile().step after one heavy Step inside this module: 0 when the replacement "
        "clock is the one Box2D calls.");
}

}  // namespace evite::bindings
