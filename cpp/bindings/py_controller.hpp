// A robot controller written in Python: the trampoline through which a Python subclass of
// evite._core.RobotController overrides act(), begin_epoch(), last_decision() and decision_space(), so that the
// batch runner drives it as it drives a C++ controller (docs/plugins.md).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "sim/epuck.hpp"
#include "sim/robot_controller.hpp"

namespace evite::bindings {

/// Wheel speeds that a Python controller's act() returned and the robot cannot take: not two numbers, not finite,
/// or beyond the e-puck's [-1000, 1000] steps/s. Python sees it as evite._core.WheelsError, a ValueError.
class WheelsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The trampoline of evite._core.RobotController. Each call takes the GIL (the batch runner runs without it) and
/// calls the Python method; act()'s result is checked before the robot takes it. A method the subclass does not
/// define keeps the base's behaviour (act() alone must be defined).
class PyRobotController : public sim::RobotController {
 public:
  void begin_epoch() override {
    ++epoch_;
    step_ = 0;
    pybind11::gil_scoped_acquire gil;
    if (pybind11::function f = pybind11::get_override(this, "begin_epoch")) f();
  }

  void act(const float* ir, float* wheels) override {
    pybind11::gil_scoped_acquire gil;
    pybind11::function f = pybind11::get_override(this, "act");
    if (!f) throw std::runtime_error("a Python controller (a subclass of RobotController) must define act(ir)");
    pybind11::array_t<float> reading(sim::epuck::kNumIR);
    std::copy(ir, ir + sim::epuck::kNumIR, reading.mutable_data());
    const pybind11::object out = f(reading);
    // two finite speeds within the motors' range, or the run stops here, saying where
    const auto a = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>::ensure(out);
    const std::string where = " at step " + std::to_string(step_) + " of epoch " + std::to_string(epoch_ < 0 ? 0 : epoch_);
    if (!a || a.ndim() != 1 || a.shape(0) != 2)
      throw WheelsError("act() must return two wheel speeds (left, right), got " +
                        std::string(pybind11::repr(out)) + where);
    const double left = a.data()[0], right = a.data()[1];
    if (!std::isfinite(left) || !std::isfinite(right) || std::fabs(left) > sim::epuck::kMaxSpeed ||
        std::fabs(right) > sim::epuck::kMaxSpeed)
      throw WheelsError("act() returned wheels (" + number(left) + ", " + number(right) + ")" + where +
                        ": each must be a finite speed in [-1000, 1000] steps/s");
    wheels[0] = float(left);
    wheels[1] = float(right);
    ++step_;
  }

  sim::StepDecision last_decision() const override {
    pybind11::gil_scoped_acquire gil;
    pybind11::function f = pybind11::get_override(this, "last_decision");
    if (!f) return {};
    const pybind11::object d = f();
    if (d.is_none()) return {};
    const auto t = pybind11::cast<pybind11::tuple>(d);
    if (t.size() != 3 && t.size() != 4)
      throw std::invalid_argument("last_decision() must return (mode, state, action[, score]) or None, got " +
                                  std::string(pybind11::repr(d)));
    return {t[0].cast<int>(), t[1].cast<int>(), t[2].cast<int>(), t.size() == 4 ? t[3].cast<float>() : 0.0f};
  }

  sim::DecisionSpace decision_space() const override {
    pybind11::gil_scoped_acquire gil;
    pybind11::function f = pybind11::get_override(this, "decision_space");
    if (!f) return {};
    const auto t = pybind11::cast<pybind11::tuple>(f());
    if (t.size() != 2) throw std::invalid_argument("decision_space() must return (n_states, n_actions)");
    return {t[0].cast<int>(), t[1].cast<int>()};
  }

 private:
  static std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
  }

  int epoch_ = -1;  // begin_epoch() calls so far, less one: the epoch running
  int step_ = 0;    // act() calls in this epoch
};

}  // namespace evite::bindings
