#include "evolution/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "evite/fields/text.hpp"
#include "evite/random/splitmix64.hpp"
#include "evolution/neural_controller.hpp"
#include "sim/coverage.hpp"
#include "sim/rng.hpp"
#include "sim/world.hpp"

namespace evite::evolution {

void check_rollout(const RolloutDef& def) {
  fields::check_ranges(def);
  fields::check_ranges(def.world);
}

void rollout_genome(const sim::Arena& arena, const float* genome, uint64_t seed, const RolloutDef& def,
                    float* sensors, float* motors, sim::EpochStats* stats, bool measure_coverage, float* poses) {
  check_rollout(def);
  NeuralController controller(genome, neural::kGenomeSize);
  sim::WorldDef wd;
  wd.seed = seed;
  wd.world = def.world;
  sim::World world(arena, wd);
  const int robot = world.add_robot();
  std::unique_ptr<sim::Coverage> coverage = measure_coverage ? std::make_unique<sim::Coverage>(arena) : nullptr;
  for (int e = 0; e < def.epochs; ++e) {
    const size_t off = size_t(e) * size_t(def.steps);
    sim::Recording rec;
    rec.sensors = sensors + off * sim::epuck::kNumIR;
    rec.motors = motors + off * 2;
    rec.poses = poses ? poses + off * 3 : nullptr;
    const sim::Pose start = jittered_start(arena, def, seed, e);
    const sim::EpochStats s = sim::run_epoch(world, robot, controller, def.steps, coverage.get(), rec, &start);
    if (stats) stats[e] = s;
  }
}

sim::Pose jittered_start(const sim::Arena& arena, const RolloutDef& def, uint64_t seed, int epoch) {
  sim::Pose p = arena.start;
  if (def.start_jitter_m == 0.0 && def.start_jitter_rad == 0.0) return p;
  // a stream of its own: (seed, epoch) through splitmix64, apart from the world's robot streams
  uint64_t sm = seed ^ 0x6A09E667F3BCC909ull;
  for (int k = 0; k <= epoch; ++k) random::splitmix64(sm);
  sim::WorldRng rng(random::splitmix64(sm));
  if (def.start_jitter_m > 0) {
    const double r = sim::epuck::kBodyRadius;
    for (int t = 0; t < kJitterTries; ++t) {
      const double x = arena.start.x + def.start_jitter_m * rng.normal();
      const double y = arena.start.y + def.start_jitter_m * rng.normal();
      if (x < arena.xmin + r || x > arena.xmax - r || y < arena.ymin + r || y > arena.ymax - r) continue;
      if (sim::distance_to_walls(arena, x, y) < r + kJitterClearance) continue;
      p.x = x;
      p.y = y;
      break;
    }
  }
  p.theta = arena.start.theta + def.start_jitter_rad * rng.normal();
  return p;
}

namespace {

// H = -sum p ln p of the values of `keys` (sorted here, so that equal values are adjacent)
double entropy_of_keys(std::vector<uint64_t>& keys) {
  if (keys.empty()) return 0.0;
  std::sort(keys.begin(), keys.end());
  // H = -sum p ln p over the runs of equal keys
  double h = 0.0;
  const double inv_n = 1.0 / double(keys.size());
  size_t run = 1;
  for (size_t k = 1; k <= keys.size(); ++k) {
    if (k < keys.size() && keys[k] == keys[k - 1]) {
      ++run;
      continue;
    }
    const double p = double(run) * inv_n;
    h -= p * std::log(p);
    run = 1;
  }
  return h > 0.0 ? h : 0.0;
}

}  // namespace

double sensorimotor_entropy(const int32_t* sensor_labels, const int32_t* motor_labels, int64_t n) {
  if (n <= 0) return 0.0;
  // one 64-bit key per state
  std::vector<uint64_t> keys(static_cast<size_t>(n));
  for (int64_t t = 0; t < n; ++t)
    keys[size_t(t)] = (uint64_t(uint32_t(sensor_labels[t])) << 32) | uint64_t(uint32_t(motor_labels[t]));
  return entropy_of_keys(keys);
}

double label_entropy(const int32_t* labels, int64_t n) {
  if (n <= 0) return 0.0;
  std::vector<uint64_t> keys(static_cast<size_t>(n));
  for (int64_t t = 0; t < n; ++t) keys[size_t(t)] = uint64_t(uint32_t(labels[t]));
  return entropy_of_keys(keys);
}

double phase1_entropy(Phase1Entropy kind, const int32_t* sensor_labels, const int32_t* motor_labels, int64_t n) {
  switch (kind) {
    case Phase1Entropy::Sensor: return label_entropy(sensor_labels, n);
    case Phase1Entropy::Sum: return label_entropy(sensor_labels, n) + label_entropy(motor_labels, n);
    case Phase1Entropy::Pairs: break;
  }
  return sensorimotor_entropy(sensor_labels, motor_labels, n);
}

void score_trajectories(const float* sensors, const float* motors, int genomes, int epochs, int steps,
                        GrowingEpsilonClusters& sensor_clusters, GrowingEpsilonClusters& motor_clusters,
                        double* fitness, int32_t* sensor_labels, int32_t* motor_labels, int threads,
                        const ScoreDef& def) {
  if (sensor_clusters.dim() != sim::epuck::kNumIR)
    throw std::invalid_argument("sensor clusters must have dim 8, got " + std::to_string(sensor_clusters.dim()));
  if (motor_clusters.dim() != 2)
    throw std::invalid_argument("motor clusters must have dim 2, got " + std::to_string(motor_clusters.dim()));
  if (genomes < 0 || epochs < 1 || steps < 1) throw std::invalid_argument("score_trajectories: empty epochs or steps");
  fields::check_ranges(def);
  // ε-assign every vector in genome, epoch, step order
  const int64_t n = int64_t(genomes) * epochs * steps;
  std::vector<int32_t> s_own, a_own;
  if (!sensor_labels) {
    s_own.resize(static_cast<size_t>(n));
    sensor_labels = s_own.data();
  }
  if (!motor_labels) {
    a_own.resize(static_cast<size_t>(n));
    motor_labels = a_own.data();
  }
  // the sensor vectors in the clustering space (raw: as they are)
  std::vector<float> transformed;
  if (def.sensor_space != robot::SensorSpace::Raw) {
    transformed.resize(static_cast<size_t>(n) * sim::epuck::kNumIR);
    robot::sensor_transform(def.sensor_space, def.ir_table, sensors, transformed.data(),
                            long(n) * sim::epuck::kNumIR);
    sensors = transformed.data();
  }
  sensor_clusters.assign_batch(sensors, n, sensor_labels, threads);
  motor_clusters.assign_batch(motors, n, motor_labels, threads);
  // each genome: the mean of its epochs' entropies
  for (int g = 0; g < genomes; ++g) {
    double sum = 0.0;
    for (int e = 0; e < epochs; ++e) {
      const size_t off = (size_t(g) * size_t(epochs) + size_t(e)) * size_t(steps);
      sum += phase1_entropy(def.entropy, sensor_labels + off, motor_labels + off, steps);
    }
    fitness[g] = sum / double(epochs);
  }
}

}  // namespace evite::evolution
