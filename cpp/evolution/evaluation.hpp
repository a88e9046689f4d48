// Phase-1 batch evaluation (the paper's §3.1): roll out neural genomes in the
// simulator, then score each trajectory by the entropy of its sensori-motor
// states under run-long ε-clusters.
#pragma once

#include <cstdint>

#include "evite/robot/ir.hpp"
#include "evite/robot/sensor_model.hpp"
#include "sim/arena.hpp"
#include "evolution/epsilon_clusters.hpp"
#include "sim/runner.hpp"
#include "sim/world.hpp"

namespace evite::evolution {

/// How one genome is rolled out besides its world, one line each: name,
/// type, default, range, unit, meaning (evite/fields/field.hpp).
#define EVITE_ROLLOUT_FIELDS(F)                                                                                    \
  F(epochs, int, 1, fields::at_least(1), "epochs", "epochs per genome, each from the arena's start pose")          \
  F(steps, int, 2000, fields::at_least(1), "steps", "control steps per epoch (sim.time_step each)")                         \
  F(start_jitter_m, double, 0.0, fields::at_least(0), "m",                                                          \
    "std of each epoch's start position offset from the arena's start, per axis (0: the start itself)")            \
  F(start_jitter_rad, double, 0.0, fields::at_least(0), "rad", "std of each epoch's start heading offset (0: the start heading)")

/// How one genome is rolled out (EVITE_ROLLOUT_FIELDS, and the world's options); checked by check_rollout.
struct RolloutDef {
  EVITE_ROLLOUT_FIELDS(EVITE_FIELD_MEMBER)
  sim::WorldOptions world;  ///< the world's noise, IR table and contact model
};
EVITE_FIELD_TABLE(RolloutDef, EVITE_ROLLOUT_FIELDS)

/// Throws std::invalid_argument ("NAME must be RANGE, got VALUE") when a field of def or of its world is out of range.
void check_rollout(const RolloutDef& def);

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
/// wheel speeds, steps/s); stats (epochs entries) may be null. With
/// `measure_coverage`, the stats' coverage counts are measured too (over the
/// genome's epochs, as one run's; phase 1 itself does without). poses may be
/// null too, or receive epochs × steps × 3 (x m, y m, theta rad after each
/// step: what a behaviour descriptor of novelty search reads). Throws
/// std::invalid_argument on a bad def or genome.
void rollout_genome(const sim::Arena& arena, const float* genome, uint64_t seed, const RolloutDef& def,
                    float* sensors, float* motors, sim::EpochStats* stats, bool measure_coverage = false,
                    float* poses = nullptr);

/// What phase 1's entropy (the paper's Eq. 2) is taken over, per epoch.
enum class Phase1Entropy : uint8_t {
  Pairs = 0,   ///< the (sensor cluster, motor cluster) pairs
  Sensor = 1,  ///< the sensor clusters alone (the paper's section 3.1 text)
  Sum = 2,     ///< the sensor clusters' entropy plus the motor clusters'
};
inline constexpr int kPhase1EntropyCount = 3;

/// "pairs", "sensor", "sum".
constexpr const char* option_name(Phase1Entropy e) {
  return e == Phase1Entropy::Sensor ? "sensor" : (e == Phase1Entropy::Sum ? "sum" : "pairs");
}
constexpr int option_count(Phase1Entropy) { return kPhase1EntropyCount; }

/// How trajectories are scored, one line each: name, type, default, range, unit, meaning; first the sensor
/// model's fields (evite/robot/sensor_model.hpp), the sensor space distance by default, the IR table the rollouts'.
#define EVITE_SCORE_FIELDS(F)                                                                                      \
  EVITE_SENSOR_MODEL_FIELDS(F, ::evite::robot::SensorSpace::Distance, , )                                           \
  F(entropy, Phase1Entropy, Phase1Entropy::Sensor, fields::kOptions, "",                                            \
    "the fitness's entropy: of (sensor, motor) cluster pairs, of the sensor clusters alone, or the sum of both "     \
    "spaces' entropies")

/// How trajectories are scored (EVITE_SCORE_FIELDS); checked by score_trajectories.
struct ScoreDef {
  EVITE_SCORE_FIELDS(EVITE_FIELD_MEMBER)
};
EVITE_FIELD_TABLE(ScoreDef, EVITE_SCORE_FIELDS)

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
