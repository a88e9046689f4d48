// What the batch runner drives: a controller maps IR readings to wheel speeds.
#pragma once

#include <cstdint>

#include "sim/epuck.hpp"
#include "sim/rng.hpp"

namespace evite::sim {

/// What a controller decided at its last act(), for the record: its mode and,
/// for a controller over sensor and action clusters, the state it read, the
/// action it chose and that action's score. -1 where it has none.
struct StepDecision {
  int mode = -1;       ///< 0 babbling, 1 curious, 2 exploratory; -1 for controllers without modes
  int state = -1;      ///< the sensor cluster i of the reading; -1 for controllers without clusters
  int action = -1;     ///< the action cluster j chosen; -1 for controllers without clusters
  float score = 0.0f;  ///< the curious score of j (0 in the other modes and without clusters)
};

/// The states and actions that a controller's last_decision() names: each
/// state in [0, n_states), each action in [0, n_actions); 0 and 0 for a
/// controller that names none.
struct DecisionSpace {
  int n_states = 0;   ///< the states a decision's state indexes
  int n_actions = 0;  ///< the actions a decision's action indexes
};

/// A controller for one robot. The batch runner calls begin_epoch() at each
/// epoch start, then act() once per control step.
class RobotController {
 public:
  virtual ~RobotController() = default;
  /// A new epoch begins (the robot is back at its start pose).
  virtual void begin_epoch() {}
  /// ir: 8 raw IR values in [0, 4095]; writes wheel speeds (left, right) in
  /// steps/s, each in [-1000, 1000].
  virtual void act(const float* ir, float* wheels) = 0;
  /// What the last act() decided (all -1 for a controller without modes or clusters).
  virtual StepDecision last_decision() const { return {}; }
  /// The states and actions last_decision() names, for a tally of the run's (state, action) decisions.
  virtual DecisionSpace decision_space() const { return {}; }
  /// The values behind the last act()'s choice, for the record: for j < n, Q(i, j) in nats and Pr(stay | i, j)
  /// of the state i it read, as the choice saw them. A controller without clusters writes nothing.
  virtual void last_rows(float* q, float* stay, int n) const {
    (void)q;
    (void)stay;
    (void)n;
  }
};

/// Modes a controller may report through last_decision().
inline constexpr int kNumModes = 3;

/// A Braitenberg obstacle avoider (the e-puck's classic demo): each wheel
/// runs forward at cruise speed, slowed by the proximity of the sensors on
/// the other side, so the robot veers away from walls.
class BraitenbergController final : public RobotController {
 public:
  /// cruise: forward wheel speed with nothing in range, steps/s
  explicit BraitenbergController(float cruise = 600.0f) : cruise_(cruise) {}
  void act(const float* ir, float* wheels) override;

 private:
  float cruise_;
};

/// Random actions, the reference a learner must beat: every `hold` steps a new
/// (left, right) pair, each wheel uniform in [-1000, 1000] steps/s, from its
/// own generator (seeded explicitly, restarted by nothing but reseed()).
class RandomController final : public RobotController {
 public:
  /// seed: the generator's seed; hold: steps each draw is kept (>= 1)
  explicit RandomController(uint64_t seed, int hold = 1);
  void act(const float* ir, float* wheels) override;

 private:
  WorldRng rng_;
  int hold_, left_in_hold_ = 0;
  float wheels_[2] = {0.0f, 0.0f};
};

}  // namespace evite::sim
