// The batch runner: whole epochs of one robot in C++, no Python per step.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/coverage.hpp"
#include "sim/robot_controller.hpp"
#include "sim/world.hpp"

namespace evite::sim {

/// What one epoch gives.
struct EpochStats {
  int p1 = 0;              ///< squares visited at least once
  int p2 = 0;              ///< squares visited at least twice
  int p1_centre = 0;       ///< squares the robot's centre entered at least once
  int p2_centre = 0;       ///< squares the robot's centre entered at least twice
  int p1_run = 0;          ///< squares visited at least once since the coverage began (the run), at the epoch's end
  int p2_run = 0;          ///< squares visited at least twice since the coverage began, at the epoch's end
  int p2_run_epochs = 0;   ///< squares visited in at least two epochs since the coverage began, at the epoch's end
  int p1_run_centre = 0;   ///< squares the centre entered at least once since the coverage began, at the epoch's end
  int p2_run_centre = 0;   ///< squares the centre entered at least twice since the coverage began, at the epoch's end
  int64_t collisions = 0;  ///< steps in contact with a wall or a robot
  int64_t modes[kNumModes] = {0, 0, 0};  ///< steps in each mode of the controller (if it has modes)
  // how the robot moved: what tells a sweep of the arena from a circle in one place
  double path_m = 0.0;     ///< length of the centre's path, metres
  double net_m = 0.0;      ///< sum over the epoch's whole kDisplacementWindow-step windows of the centre's net displacement, metres
  int windows = 0;         ///< those windows
  int64_t free_steps = 0;  ///< steps whose eight rays met nothing within the IR range (the robot sees no wall)
};

/// The window of the net displacement in EpochStats: 100 steps (3.2 s, about
/// half of the 175 steps the paper gives for crossing its arenas).
inline constexpr int kDisplacementWindow = 100;

/// Per (state, action) counts of a controller's decisions, row-major
/// n_states × n_actions, incremented at each step whose decision names both.
struct DecisionTally {
  int64_t* counts = nullptr;
  int n_states = 0;
  int n_actions = 0;
};

/// Optional outputs of run_epoch besides its EpochStats: per-step arrays, each
/// a pointer to steps × width values (or null), and a tally of decisions.
struct Recording {
  float* sensors = nullptr;      ///< steps × 8 raw IR values read at each step
  float* motors = nullptr;       ///< steps × 2 wheel speeds commanded at each step, steps/s
  float* poses = nullptr;        ///< steps × 3 (x m, y m, theta rad) after each step
  float* rays = nullptr;         ///< steps × 8 noise-free ray distances the readings came from, metres
  int32_t* decisions = nullptr;  ///< steps × 3 mode, state, action of the controller's decision (-1: none)
  float* scores = nullptr;       ///< steps: the curious score of the chosen action
  int32_t* counts = nullptr;     ///< steps × 3 the epoch's p1, p2 and collisions so far, after each step (needs coverage)
  /// steps × row_width each: Q(i, ·) and Pr(stay | i, ·) of the decision's state i, as the controller chose
  /// (RobotController::last_rows; left as they were for a controller without clusters)
  float* q_rows = nullptr;
  float* stay_rows = nullptr;
  int row_width = 0;             ///< the rows' width: the controller's action clusters
  DecisionTally tally;           ///< counts of (state, action) decisions, added to (not cleared)
};

/// Runs one epoch of `steps` control steps for robot `robot`: it restarts at
/// `start` (the arena's start pose if null), and each step it senses, asks the
/// controller, drives and updates coverage (if given). Other robots in the
/// world stand still.
EpochStats run_epoch(World& world, int robot, RobotController& controller, int steps, Coverage* coverage,
                     const Recording& rec = {}, const Pose* start = nullptr);


/// Runs every robot of the world together for `steps` control steps from
/// where they stand: each senses, its controller acts, then the world steps
/// once; coverages[k] (may be null) follows robot k. Returns each robot's stats.
std::vector<EpochStats> run_together(World& world, RobotController* const* controllers, Coverage* const* coverages,
                                     int steps);

/// n poses in the arena's free space, each at least `clearance` metres from
/// every wall and 2 × radius + clearance from the others; the first is the start pose.
/// Throws std::runtime_error when they do not fit.
std::vector<Pose> scatter_poses(const Arena& arena, int n, uint64_t seed, double clearance = 0.005);

}  // namespace evite::sim
