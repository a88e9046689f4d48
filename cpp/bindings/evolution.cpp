// Bindings of phase 1: the neural controller, ε-clusters, batch rollout and scoring.
#include "bindings/evolution.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings/arrays.hpp"
#include "bindings/fields.hpp"
#include "bindings/options.hpp"
#include "sim/arena.hpp"
#include "evolution/epsilon_clusters.hpp"
#include "evolution/evaluation.hpp"
#include "evolution/neural_controller.hpp"

namespace py = pybind11;
namespace robot = evite::robot;
using namespace evite::sim;
using namespace evite::evolution;

namespace evite::bindings {

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using Int32Array = py::array_t<int32_t, py::array::c_style | py::array::forcecast>;
using SeedArray = py::array_t<uint64_t, py::array::c_style | py::array::forcecast>;

// a rollout's definition from the keyword arguments: its own fields and its world's, checked
RolloutDef make_rollout(const py::kwargs& options) {
  RolloutDef d;
  set_from_kwargs(options, {target(&d), target(&d.world)}, "");
  check_rollout(d);
  return d;
}

// genomes (N, P) and seeds (N,): checked, N returned
py::ssize_t check_genomes(const FloatArray& genomes, const SeedArray& seeds) {
  check_shape(genomes, "genomes", {-1, neural::kGenomeSize}, "(N, 112)");
  const py::ssize_t n = genomes.shape(0);
  check_shape(seeds, "seeds", {n}, ("(" + std::to_string(n) + ",) to match genomes").c_str());
  return n;
}

// roll out N genomes without the GIL; returns sensors (N, E, T, 8), motors (N, E, T, 2), collisions and the
// coverage of each epoch (N, E) and, with poses, poses (N, E, T, 3)
py::dict rollout_genomes(const Arena& arena, const FloatArray& genomes, const SeedArray& seeds, bool coverage,
                         bool with_poses,
                         const py::kwargs& options) {
  const RolloutDef def = make_rollout(options);
  const int epochs = def.epochs, steps = def.steps;
  const py::ssize_t n = check_genomes(genomes, seeds);
  py::array_t<float> sensors({n, py::ssize_t(epochs), py::ssize_t(steps), py::ssize_t(epuck::kNumIR)});
  py::array_t<float> motors({n, py::ssize_t(epochs), py::ssize_t(steps), py::ssize_t(2)});
  py::array_t<int64_t> collisions({n, py::ssize_t(epochs)});
  py::array_t<int32_t> p1({n, py::ssize_t(epochs)}), p1_run({n, py::ssize_t(epochs)});
  py::array_t<float> poses;
  if (with_poses) poses = py::array_t<float>({n, py::ssize_t(epochs), py::ssize_t(steps), py::ssize_t(3)});
  float* pp = with_poses ? poses.mutable_data() : nullptr;
  const float* g = genomes.data();
  const uint64_t* sd = seeds.data();
  float* sp = sensors.mutable_data();
  float* mp = motors.mutable_data();
  int64_t* cp = collisions.mutable_data();
  int32_t* p1p = p1.mutable_data();
  int32_t* p1r = p1_run.mutable_data();
  {
    py::gil_scoped_release release;
    const size_t per = size_t(epochs) * size_t(steps);
    std::vector<EpochStats> stats(static_cast<size_t>(epochs));
    for (py::ssize_t k = 0; k < n; ++k) {
      rollout_genome(arena, g + size_t(k) * neural::kGenomeSize, sd[k], def, sp + size_t(k) * per * epuck::kNumIR,
                     mp + size_t(k) * per * 2, stats.data(), coverage,
                     pp ? pp + size_t(k) * per * 3 : nullptr);
      for (int e = 0; e < epochs; ++e) {
        const size_t at = size_t(k) * size_t(epochs) + size_t(e);
        cp[at] = stats[size_t(e)].collisions;
        p1p[at] = stats[size_t(e)].p1;
        p1r[at] = stats[size_t(e)].p1_run;
      }
    }
  }
  py::dict out;
  out["sensors"] = sensors;
  out["motors"] = motors;
  out["collisions"] = collisions;
  out["p1"] = p1;
  out["p1_run"] = p1_run;
  if (with_poses) out["poses"] = poses;
  return out;
}

// fitness (N,) of trajectories (N, E, T, 8) and (N, E, T, 2); grows the clusters
py::dict score(const FloatArray& sensors, const FloatArray& motors, GrowingEpsilonClusters& sc,
               GrowingEpsilonClusters& mc, bool labels, int threads, const py::kwargs& options) {
  ScoreDef def;
  set_from_kwargs(options, {target(&def)}, "");
  check_shape(sensors, "sensors", {-1, -1, -1, epuck::kNumIR}, "(N, E, T, 8)");
  const py::ssize_t n = sensors.shape(0), e = sensors.shape(1), t = sensors.shape(2);
  check_shape(motors, "motors", {n, e, t, 2},
              ("(" + std::to_string(n) + ", " + std::to_string(e) + ", " + std::to_string(t) + ", 2) to match sensors")
                  .c_str());
  if (e < 1 || t < 1) throw py::value_error("sensors must hold at least one epoch of one step, got " + shape_of(sensors));
  py::array_t<double> fitness(n);
  py::array_t<int32_t> s_lab, a_lab;
  if (labels) {
    s_lab = py::array_t<int32_t>({n, e, t});
    a_lab = py::array_t<int32_t>({n, e, t});
  }
  const float* sp = sensors.data();
  const float* mp = motors.data();
  double* fp = fitness.mutable_data();
  int32_t* slp = labels ? s_lab.mutable_data() : nullptr;
  int32_t* alp = labels ? a_lab.mutable_data() : nullptr;
  {
    py::gil_scoped_release release;
    score_trajectories(sp, mp, int(n), int(e), int(t), sc, mc, fp, slp, alp, threads, def);
  }
  py::dict out;
  out["fitness"] = fitness;
  if (labels) {
    out["sensor_labels"] = s_lab;
    out["motor_labels"] = a_lab;
  }
  return out;
}

}  // namespace

void bind_evolution(py::module_& m) {
  m.attr("GENOME_SIZE") = neural::kGenomeSize;
  m.attr("NN_HIDDEN") = neural::kHidden;

  py::class_<NeuralController, RobotController>(
      m, "NeuralController",
      "The phase-1 network: 8 IR inputs (raw / 4095) and a bias, 10 tanh hidden units, 2 tanh outputs\n"
      "× 1000 steps/s. The genome is 112 float32 weights: hidden unit h uses genome[9h:9h+8] (inputs)\n"
      "and genome[9h+8] (bias); output o uses genome[90+11o:90+11o+10] (hidden) and genome[90+11o+10] (bias).")
      .def(py::init([](const FloatArray& genome) {
             check_shape(genome, "genome", {neural::kGenomeSize}, "(112,)");
             return NeuralController(genome.data(), neural::kGenomeSize);
           }),
           py::arg("genome"))
      .def_property_readonly("genome", [](const NeuralController& c) {
        py::array_t<float> a(neural::kGenomeSize);
        std::copy(c.genome().begin(), c.genome().end(), a.mutable_data());
        return a;
      });

  py::class_<GrowingEpsilonClusters>(m, "EpsilonClusters",
                              "Incremental ε-clustering: a vector farther than ε from every centre founds a new\n"
                              "cluster; others join their nearest centre. Centres never move.")
      .def(py::init<int, double>(), py::arg("dim"), py::arg("epsilon"))
      .def_property_readonly("dim", &GrowingEpsilonClusters::dim)
      .def_property_readonly("epsilon", &GrowingEpsilonClusters::epsilon)
      .def_property_readonly("size", &GrowingEpsilonClusters::size)
      .def("__len__", &GrowingEpsilonClusters::size)
      .def_property_readonly("centres", [](const GrowingEpsilonClusters& c) {
        py::array_t<float> a({py::ssize_t(c.size()), py::ssize_t(c.dim())});
        std::copy(c.centres().begin(), c.centres().end(), a.mutable_data());
        return a;
      }, "(size, dim) float32 centres in creation order")
      .def("assign", [](GrowingEpsilonClusters& c, const FloatArray& x) {
        check_shape(x, "vectors", {-1, c.dim()}, ("(n, " + std::to_string(c.dim()) + ")").c_str());
        const py::ssize_t n = x.shape(0);
        py::array_t<int32_t> labels(n);
        const float* xp = x.data();
        int32_t* lp = labels.mutable_data();
        {
          py::gil_scoped_release release;
          int prev = -1;
          for (py::ssize_t k = 0; k < n; ++k) prev = lp[k] = c.assign(xp + size_t(k) * size_t(c.dim()), prev);
        }
        return labels;
      }, py::arg("vectors"), "Labels of (n, dim) vectors, assigned in row order; adds clusters as needed.")
      .def("assign_batch", [](GrowingEpsilonClusters& c, const FloatArray& x, int threads) {
        check_shape(x, "vectors", {-1, c.dim()}, ("(n, " + std::to_string(c.dim()) + ")").c_str());
        py::array_t<int32_t> labels(x.shape(0));
        const float* xp = x.data();
        int32_t* lp = labels.mutable_data();
        const int64_t n = x.shape(0);
        {
          py::gil_scoped_release release;
          c.assign_batch(xp, n, lp, threads);
        }
        return labels;
      }, py::arg("vectors"), py::kw_only(), py::arg("threads") = 0,
         "The labels assign() would give, with the search on `threads` threads (0: all cores).")
      .def("nearest", [](const GrowingEpsilonClusters& c, const FloatArray& x) {
        check_shape(x, "vectors", {-1, c.dim()}, ("(n, " + std::to_string(c.dim()) + ")").c_str());
        const py::ssize_t n = x.shape(0);
        py::array_t<int32_t> labels(n);
        for (py::ssize_t k = 0; k < n; ++k) labels.mutable_data()[k] = c.nearest(x.data() + size_t(k) * size_t(c.dim()));
        return labels;
      }, py::arg("vectors"), "Nearest-centre labels of (n, dim) vectors (-1 when empty); adds nothing.")
      .def_static("from_centres", [](const FloatArray& centres, double epsilon) {
        if (centres.ndim() != 2) throw py::value_error("centres must have shape (n, dim), got " + shape_of(centres));
        GrowingEpsilonClusters c(int(centres.shape(1)), epsilon);
        for (py::ssize_t k = 0; k < centres.shape(0); ++k) c.add_centre(centres.data() + size_t(k) * size_t(c.dim()));
        return c;
      }, py::arg("centres"), py::arg("epsilon"), "Restores clusters from saved (n, dim) centres.");

  m.def("rollout_genomes", &rollout_genomes, py::arg("arena"), py::arg("genomes"), py::arg("seeds"), py::kw_only(),
        py::arg("coverage") = false, py::arg("poses") = false,
        ("Rolls out genomes (N, 112) float32, genome k in a fresh world seeded with seeds[k] (N,) uint64,\n"
         "without the GIL. Returns a dict: sensors (N, E, T, 8) raw IR, motors (N, E, T, 2) steps/s,\n"
         "collisions (N, E), and with coverage=True per epoch p1 (N, E), the squares the disk covered in it, and\n"
         "p1_run (N, E), those it covered since the genome's first epoch, at the epoch's end (0 without; phase 1\n"
         "measures none); with poses=True, poses (N, E, T, 3): x, y (m) and theta (rad) after each step.\n"
         "The other keyword arguments are a rollout's fields (FIELDS['rollout']) and its worlds'\n"
         "options (FIELDS['world'], see World). A jittered start is drawn from a stream of its own seeded by\n"
         "(seed, epoch); a position is redrawn until the disk lies 5 mm clear of every wall (after 1000 misses,\n"
         "the start position).\n" +
         parameter_list(fields::table_of<RolloutDef>()))
            .c_str());
  m.def("score_trajectories", &score, py::arg("sensors"), py::arg("motors"), py::arg("sensor_clusters"),
        py::arg("motor_clusters"), py::kw_only(), py::arg("labels") = false, py::arg("threads") = 0,
        "Fitness (N,) of trajectories sensors (N, E, T, 8) and motors (N, E, T, 2): transforms the raw sensor\n"
        "vectors into sensor_space ('raw'; 'distance' on ir_table's curve; 'log'; see sensor_transform),\n"
        "then ε-assigns every vector in\n"
        "genome, epoch, step order (growing the clusters) and averages over epochs the entropy, in nats, of\n"
        "the (sensor cluster, motor cluster) states (entropy='pairs'), of the sensor clusters alone ('sensor')\n"
        "or the sum of the sensor and motor clusters' entropies ('sum'). Returns a dict: fitness and, with labels=True,\n"
        "sensor_labels and motor_labels (N, E, T). The search runs on `threads` threads (0: all cores);\n"
        "the result does not depend on it. The other keyword arguments are ScoreDef's fields (FIELDS['score']).");
  m.def("sensorimotor_entropy", [](const Int32Array& s, const Int32Array& a) {
    check_shape(s, "sensor_labels", {-1}, "(n,)");
    check_shape(a, "motor_labels", {s.shape(0)}, ("(" + std::to_string(s.shape(0)) + ",) to match sensor_labels").c_str());
    return sensorimotor_entropy(s.data(), a.data(), s.shape(0));
  }, py::arg("sensor_labels"), py::arg("motor_labels"), "Entropy in nats of the (sensor, motor) label pairs.");
  m.def("phase1_entropy", [](const Int32Array& s, const Int32Array& a, const std::string& entropy) {
    check_shape(s, "sensor_labels", {-1}, "(n,)");
    check_shape(a, "motor_labels", {s.shape(0)}, ("(" + std::to_string(s.shape(0)) + ",) to match sensor_labels").c_str());
    const auto kind = parse_option<Phase1Entropy>("entropy", entropy);
    return phase1_entropy(kind, s.data(), a.data(), s.shape(0));
  }, py::arg("sensor_labels"), py::arg("motor_labels"), py::kw_only(), py::arg("entropy"),
     "Phase 1's entropy in nats of one epoch's labels: 'pairs', 'sensor' or 'sum' (see score_trajectories).");
}

}  // namespace evite::bindings
