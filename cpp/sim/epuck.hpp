// The e-puck as Webots models it (SPEC §1; Webots E-puck.proto).
#pragma once

#include <array>

namespace evite::sim::epuck {

inline constexpr int kNumIR = 8;                 ///< IR sensors ps0..ps7
inline constexpr double kBodyRadius = 0.037;     ///< m (7.4 cm diameter)
inline constexpr double kMass = 0.15;            ///< kg
inline constexpr double kWheelRadius = 0.0205;   ///< m
inline constexpr double kAxleLength = 0.052;     ///< m
inline constexpr double kMaxSpeed = 1000.0;      ///< steps/s; 1000 steps/s = 1 rev/s
inline constexpr double kRadPerStep = 6.283185307179586 / 1000.0;  ///< wheel rad per motor step
inline constexpr double kControlStep = 0.032;    ///< s, Webots' default basic time step
inline constexpr double kIRRange = 0.07;         ///< m, last row of the lookup table

/// One IR sensor's mounting in the robot frame (+x forward, +y left).
struct IRMount {
  double x, y;      ///< m
  double angle;     ///< ray direction, degrees from +x, counter-clockwise
};

/// Webots E-puck.proto
inline constexpr std::array<IRMount, kNumIR> kIRMounts{{
    {0.030, -0.010, -17.0},
    {0.022, -0.025, -46.0},
    {0.000, -0.031, -90.0},
    {-0.030, -0.015, -151.0},
    {-0.030, 0.015, 151.0},
    {0.000, 0.031, 90.0},
    {0.022, 0.025, 46.0},
    {0.030, 0.010, 17.0},
}};

/// Webots E-puckDistanceSensor lookup table: distance (m) -> raw value, noise (fraction of value).
inline constexpr int kIRRows = 10;
inline constexpr std::array<double, kIRRows> kIRDistance{0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07};
inline constexpr std::array<double, kIRRows> kIRValue{4095, 2133.33, 1465.73, 601.46, 383.84, 234.93, 158.03, 120, 104.09, 67.19};
inline constexpr std::array<double, kIRRows> kIRNoise{0.002, 0.003, 0.007, 0.0406, 0.01472, 0.0241, 0.0287, 0.04225, 0.03065, 0.04897};
inline constexpr double kIRMaxValue = 4095.0;

/// Noise-free raw value and noise fraction at a distance (m) along the ray; linear between rows,
/// the last row beyond the range.
inline void ir_lookup(double distance, double* value, double* noise_fraction) {
  if (distance <= 0) {
    *value = kIRValue[0];
    *noise_fraction = kIRNoise[0];
    return;
  }
  for (int k = 1; k < kIRRows; ++k) {
    if (distance < kIRDistance[k]) {
      const double t = (distance - kIRDistance[k - 1]) / (kIRDistance[k] - kIRDistance[k - 1]);
      *value = kIRValue[k - 1] + t * (kIRValue[k] - kIRValue[k - 1]);
      *noise_fraction = kIRNoise[k - 1] + t * (kIRNoise[k] - kIRNoise[k - 1]);
      return;
    }
  }
  *value = kIRValue[kIRRows - 1];
  *noise_fraction = kIRNoise[kIRRows - 1];
}

/// Wheel speeds (steps/s) to body velocities: forward speed (m/s) and turn rate (rad/s).
inline void differential_drive(double left, double right, double* forward, double* omega) {
  const double vl = left * kRadPerStep * kWheelRadius, vr = right * kRadPerStep * kWheelRadius;
  *forward = 0.5 * (vl + vr);
  *omega = (vr - vl) / kAxleLength;
}

}  // namespace evite::sim::epuck
