// The e-puck as Webots models it (docs/model.md; Webots E-puck.proto).
#pragma once

#include <array>

#include "evite/robot/ir.hpp"

namespace evite::sim::epuck {

inline constexpr int kNumIR = robot::kNumIR;      ///< IR sensors ps0..ps7
inline constexpr double kBodyRadius = 0.037;     ///< m (7.4 cm diameter)
inline constexpr double kMass = 0.15;            ///< kg
inline constexpr double kWheelRadius = 0.0205;   ///< m
inline constexpr double kAxleLength = 0.052;     ///< m
inline constexpr double kMaxSpeed = 1000.0;      ///< steps/s; 1000 steps/s = 1 rev/s
inline constexpr double kRadPerStep = 6.283185307179586 / 1000.0;  ///< wheel rad per motor step
inline constexpr double kControlStep = 0.032;    ///< s, Webots' default basic time step
inline constexpr double kIRRange = robot::kIRRange;  ///< m, last row of the lookup tables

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

/// The default lookup table (Webots R2022 E-puckDistanceSensor; cpp/robot/include/evite/robot/ir.hpp
/// holds every table): distance (m) -> raw value, noise (fraction of value).
inline constexpr int kIRRows = robot::kWebots2022Curve.rows;
inline constexpr const auto& kIRDistance = robot::kWebots2022Curve.distance;
inline constexpr const auto& kIRValue = robot::kWebots2022Curve.value;
inline constexpr const auto& kIRNoise = robot::kWebots2022Curve.noise;
inline constexpr double kIRMaxValue = robot::kIRMaxValue;

/// Noise-free raw value and noise fraction at a distance (m) along the ray of the default table;
/// linear between rows, the last row beyond the range.
inline void ir_lookup(double distance, double* value, double* noise_fraction) {
  robot::ir_lookup(robot::kWebots2022Curve, distance, value, noise_fraction);
}

/// Wheel speeds (steps/s) to body velocities: forward speed (m/s) and turn rate (rad/s).
inline void differential_drive(double left, double right, double* forward, double* omega) {
  const double vl = left * kRadPerStep * kWheelRadius, vr = right * kRadPerStep * kWheelRadius;
  *forward = 0.5 * (vl + vr);
  *omega = (vr - vl) / kAxleLength;
}

}  // namespace evite::sim::epuck
