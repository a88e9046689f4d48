// Phase-1 batch evaluation (the paper's §3.1): roll out neural genomes in the
// simulator, then score each trajectory by the entropy of its sensori-motor
// states under run-long ε-clusters.
#pragma once

#include <cstdint>

#include "evite/robot/ir.hpp"
#include "sim/arena.hpp"
#include "evolution/epsilon_clusters.hpp"
#include "sim/runner.hpp"
#include "sim/world.hpp"

namespace evite::evolution {

/// How one genome is rolled out; checked by rollout_genome.
struct RolloutDef {
  int epochs = 1;               ///< epochs per genome, each from the arena's start pose
  int steps = 2000;             ///< control steps per epoch (32 ms each)
  double motor_noise = 0.05;    ///< std of each wheel speed, fraction of the command
  double ir_noise_scale = 1.0;  ///< multiplies the IR lookup table's noise fractions
  /// the IR lookup table of the world (see WorldDef)
  robot::IrTable ir_table = robot::IrTable::Webots2022;
  /// the contact model of the world (see WorldDef)
  sim::Contact contact = sim::Contact::Slide;
  /// the friction coefficient under Contact::Friction (see WorldDef)
  double wall_friction = sim::WorldDef{}.wall_friction;
  /// std of each epoch's start position offset from the arena's start, m (0: the start itself)
  double start_jitter_m = 0.0;
  /// std of each epoch's start heading offset, rad (0: the start heading)
  double start_jitter_rad = 0.0;
};

/// Clearance from every wall that a jittered start position keeps beyond the body's radius, m.
inline constexpr double kJitterClearance = 0.005;
/// Draws of a jittered start position before the arena's own start position is used.
inline constexpr int kJitterTries = 1000;

/// Epoch e's start pose under def's jitter for a rollout seeded with `seed`:
/// the arena's start pose when both stds are 0; otherwise its position plus
/// a Gaussian offset (std start_jitter_m per axis), redrawn until the disk
/// lies kJitterClearance clear of every wall inside the bounds (after
/// kJitterTries misses, the start position), and its heading plus a Gaussian
/// offset (std start_jitter_rad). The draws come from a generator of their
/// own, seeded from (seed, e), so the world's noise is that of an unjittered
/// rollout.
sim::Pose jittered_start(const sim::Arena& arena, const RolloutDef& def, uint64_t seed, int epoch);

/// Rolls out one genome (kGenomeSize weights) in a fresh world seeded with
/// `seed`: def.epochs epochs of def.steps steps. Writes sensors
/// (epochs × steps × 8 raw IR values) and motors (epochs × steps × 2 commanded
/// wheel speeds, steps/s); stats (epochs entries) may be null. Throws
/// std::invalid_argument on a bad def or genome.
void rollout_genome(const sim::Arena& arena, const float* genome, uint64_t seed, const RolloutDef& def,
                    float* sensors, float* motors, sim::EpochStats* stats);

/// What phase 1's entropy (the paper's Eq. 2) is taken over, per epoch.
enum class Phase1Entropy : uint8_t {
  Pairs = 0,   ///< the (sensor cluster, motor cluster) pairs
  Sensor = 1,  ///< the sensor clusters alone (the paper's section 3.1 text)
  Sum = 2,     ///< the sensor clusters' entropy plus the motor clusters'
};
inline constexpr int kPhase1EntropyCount = 3;

/// "pairs", "sensor", "sum".
constexpr const char* phase1_entropy_name(Phase1Entropy e) {
  return e == Phase1Entropy::Sensor ? "sensor" : (e == Phase1Entropy::Sum ? "sum" : "pairs");
}

/// How trajectories are scored; checked by score_trajectories.
struct ScoreDef {
  /// the space in which sensor vectors are ε-clustered (the ε-clusters' units)
  robot::SensorSpace sensor_space = robot::SensorSpace::Raw;
  /// the IR table whose noise-free curve the distance space inverts (the rollouts' table)
  robot::IrTable ir_table = robot::IrTable::Webots2022;
  /// what each epoch's entropy is taken over
  Phase1Entropy entropy = Phase1Entropy::Pairs;
};

/// Entropy, in nats, of the empirical distribution of the n pairs
/// (sensor[t], motor[t]) of cluster labels (Eq. 2 with natural log).
double sensorimotor_entropy(const int32_t* sensor_labels, const int32_t* motor_labels, int64_t n);

/// Entropy, in nats, of the empirical distribution of n cluster labels.
double label_entropy(const int32_t* labels, int64_t n);

/// Phase 1's entropy of one epoch's n steps, in nats, as `kind` says.
double phase1_entropy(Phase1Entropy kind, const int32_t* sensor_labels, const int32_t* motor_labels, int64_t n);

/// Fitness of `genomes` trajectories laid out as genomes × epochs × steps
/// (sensors × 8 raw IR, motors × 2): each sensor vector is transformed into
/// def.sensor_space, then each vector is ε-assigned in that order, which
/// grows the clusters, and a genome's fitness is the mean over its epochs of
/// the epoch's entropy (def.entropy: of the sensori-motor pairs by default). Writes `genomes` fitness values and,
/// if not null, the labels (genomes × epochs × steps each). The search runs
/// on `threads` threads (0: all cores); the result does not depend on it.
void score_trajectories(const float* sensors, const float* motors, int genomes, int epochs, int steps,
                        GrowingEpsilonClusters& sensor_clusters, GrowingEpsilonClusters& motor_clusters,
                        double* fitness, int32_t* sensor_labels = nullptr, int32_t* motor_labels = nullptr,
                        int threads = 0, const ScoreDef& def = {});

}  // namespace evite::evolution
