#include "sim/robot_controller.hpp"

#include <stdexcept>
#include <string>

namespace evite::sim {

namespace {
// turning weight of ps0..ps7, per unit of (value - ambient) / 4095: sensors on
// the right (ps0..ps2) turn the robot left, those on the left (ps5..ps7) right
constexpr float kLeftWeights[epuck::kNumIR] = {2.0f, 1.5f, 0.8f, 0.0f, 0.0f, -0.8f, -1.5f, -2.0f};
constexpr float kAmbient = 67.19f;  // the IR reading with nothing in range
constexpr float kGain = 6.0f;       // proximity scale: near walls read ~400..4095
constexpr float kBlocked = 0.5f;    // front proximity (scaled) above which the robot spins
}  // namespace

void BraitenbergController::act(const float* ir, float* wheels) {
  float turn = 0.0f, front = 0.0f, right = 0.0f, left = 0.0f;
  for (int k = 0; k < epuck::kNumIR; ++k) {
    const float p = (ir[k] > kAmbient ? ir[k] - kAmbient : 0.0f) / 4095.0f;
    turn += kLeftWeights[k] * p;
    if (k == 0 || k == 7) front += p;
    if (k <= 2) right += p;
    if (k >= 5) left += p;
  }
  if (front * kGain > kBlocked) {
    // blocked ahead (a corner defeats the weighted turn): spin towards the freer side
    const float dir = right > left ? 1.0f : -1.0f;
    wheels[0] = -dir * cruise_;
    wheels[1] = dir * cruise_;
    return;
  }
  turn *= kGain * cruise_;
  auto clamp = [](float v) { return v > 1000.0f ? 1000.0f : (v < -1000.0f ? -1000.0f : v); };
  // obstacle on the right (ps0, ps1): turn > 0, so the left wheel slows and the right speeds up
  wheels[0] = clamp(cruise_ - turn);
  wheels[1] = clamp(cruise_ + turn);
}

RandomController::RandomController(uint64_t seed, int hold) : rng_(seed), hold_(hold) {
  if (hold < 1) throw std::invalid_argument("RandomController hold must be >= 1 step, got " + std::to_string(hold));
}

void RandomController::act(const float*, float* wheels) {
  if (left_in_hold_ == 0) {
    for (float& w : wheels_) w = float((2.0 * rng_.uniform() - 1.0) * epuck::kMaxSpeed);
    left_in_hold_ = hold_;
  }
  --left_in_hold_;
  wheels[0] = wheels_[0];
  wheels[1] = wheels_[1];
}

}  // namespace evite::sim
