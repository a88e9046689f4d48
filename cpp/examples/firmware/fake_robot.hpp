// A fake e-puck for the firmware example: eight IR readings that depend on
// the past wheel commands, made of single-precision +, -, * and integer
// conversions only, so every target computes the same readings.
#pragma once

#include <cstdint>

#include "evite/controller/rng.hpp"

namespace evite::example {

class FakeRobot {
 public:
  static constexpr int kSensors = 8;
  /// raw IR of a wall at contact and of free space (Webots E-puckDistanceSensor table ends)
  static constexpr float kContact = 4095.0f;
  static constexpr float kAmbient = 67.19f;

  explicit FakeRobot(std::uint64_t seed) : noise_(seed) {}

  /// The eight raw IR readings of the current pose.
  void read(float out[kSensors]) {
    // the wall bearing selects the sensors that see it; the distance their level
    const float near = triangle01(distance_);
    for (int d = 0; d < kSensors; ++d) {
      float x = heading_ - static_cast<float>(d);
      while (x >= 4.0f) x = x - 8.0f;
      while (x < -4.0f) x = x + 8.0f;
      const float ax = x < 0.0f ? -x : x;
      const float seen = ax < 1.0f ? 1.0f - ax : 0.0f;
      out[d] = kAmbient + (kContact - kAmbient) * seen * near + 30.0f * noise_.uniform01();
    }
  }

  /// Apply one wheel command (left, right) in steps/s for one control step.
  void drive(const float motor[2]) {
    heading_ = heading_ + (motor[0] - motor[1]) * 0.0004f + 0.013f;
    while (heading_ >= 8.0f) heading_ = heading_ - 8.0f;
    while (heading_ < 0.0f) heading_ = heading_ + 8.0f;
    distance_ = distance_ + (motor[0] + motor[1]) * 0.00011f + 0.007f;
  }

 private:
  // 1 - |2 frac(x) - 1|: a triangle wave in [0, 1] of period 1
  static float triangle01(float x) {
    float f = x - static_cast<float>(static_cast<std::int32_t>(x));
    if (f < 0.0f) f = f + 1.0f;
    const float t = 2.0f * f - 1.0f;
    return 1.0f - (t < 0.0f ? -t : t);
  }

  evite::ctl::PortableRng noise_;
  float heading_ = 0.0f;   ///< wall bearing, in sensor positions [0, 8)
  float distance_ = 0.3f;  ///< distance phase, arbitrary units
};

}  // namespace evite::example
