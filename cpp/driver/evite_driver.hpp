// The EvITE controller as a RobotController, so that the batch runner and the
// standalone binary drive a robot with it, with no Python per step.
#pragma once

#include "evite/controller/controller.hpp"
#include "sim/robot_controller.hpp"

// the adapter is the one place the simulator and the controller meet, so it
// belongs to neither's namespace
namespace evite::driver {

/// Drives a robot with an EvITE controller (any capacities). The controller
/// keeps learning: its tables persist across epochs; each epoch forgets only
/// the previous (state, action). The first failing step stops the robot and
/// is kept in status(); the run's caller checks it.
template <class C>
class EviteDriver final : public sim::RobotController {
 public:
  explicit EviteDriver(C& controller) : c_(controller) {}

  void begin_epoch() override { c_.begin_epoch(); }

  void act(const float* ir, float* wheels) override {
    ctl::Decision d;
    const ctl::Status s = status_ == ctl::Status::Ok ? c_.step(ir, wheels, &d) : status_;
    if (s != ctl::Status::Ok) {
      status_ = s;
      wheels[0] = wheels[1] = 0.0f;
      last_ = {};
      return;
    }
    last_ = {static_cast<int>(d.mode), d.state, d.action, d.score};
  }

  sim::StepDecision last_decision() const override { return last_; }

  sim::DecisionSpace decision_space() const override { return {c_.n_sensor_clusters(), c_.n_action_clusters()}; }

  // step() records the transition into the previous (state, action) before it chooses, and nothing after the
  // choice changes a window: read now, the rows are those the choice saw
  void last_rows(float* q, float* stay, int n) const override {
    if (last_.state < 0) return;
    for (int j = 0; j < n && j < c_.n_action_clusters(); ++j) {
      q[j] = c_.q(last_.state, j);
      stay[j] = c_.stay_probability(last_.state, j);
    }
  }
  ctl::Status status() const { return status_; }

 private:
  C& c_;
  ctl::Status status_ = ctl::Status::Ok;
  sim::StepDecision last_;
};

}  // namespace evite::driver
