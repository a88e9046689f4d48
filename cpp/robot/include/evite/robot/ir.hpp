// The e-puck's IR sensors as both the simulator and the controller need
// them: the lookup tables of the Webots models (distance along the ray ->
// raw value and noise), their noise-free inverse, and the sensor spaces in
// which readings are clustered.
//
// Header-only and heap-free, <cstdint> and <cstring> (memcpy) only: the simulator
// includes it to make readings, the controller (also on the Cortex-M4) to
// transform them, and neither depends on the other. Every float computation
// below uses single-precision additions, subtractions, multiplications and
// divisions only, in a fixed order, so that the host and the
// microcontroller give the same bits (the builds disable FMA contraction).
#pragma once

#include <cstdint>
#include <cstring>

namespace evite::robot {

inline constexpr int kNumIR = 8;            ///< IR sensors ps0..ps7
inline constexpr double kIRRange = 0.07;    ///< m, last row of every lookup table
inline constexpr double kIRMaxValue = 4095.0;  ///< largest raw value (12-bit ADC)
inline constexpr int kMaxIRRows = 10;       ///< rows of the longest table

/// The lookup tables the simulator offers.
enum class IrTable : std::uint8_t {
  Webots2022 = 0,  ///< Webots R2022 E-puckDistanceSensor, with its noise (the default)
  Webots6 = 1,     ///< Webots 6-7 e-puck, noise-free
};
inline constexpr int kIrTableCount = 2;

/// A lookup table: distance along the ray (m, increasing) -> raw value
/// (strictly decreasing) and noise std as a fraction of the value; linear
/// between rows, the last row beyond it.
struct IrCurve {
  int rows;
  double distance[kMaxIRRows];
  double value[kMaxIRRows];
  double noise[kMaxIRRows];
};

/// Webots R2022 E-puckDistanceSensor.proto lookupTable.
inline constexpr IrCurve kWebots2022Curve{
    10,
    {0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07},
    {4095, 2133.33, 1465.73, 601.46, 383.84, 234.93, 158.03, 120, 104.09, 67.19},
    {0.002, 0.003, 0.007, 0.0406, 0.01472, 0.0241, 0.0287, 0.04225, 0.03065, 0.04897}};

/// Webots 6-7 e-puck model (E-puck.proto of those releases), noise-free.
inline constexpr IrCurve kWebots6Curve{
    9,
    {0, 0.005, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07},
    {4095, 3474, 2211, 676, 306, 164, 90, 56, 34},
    {0, 0, 0, 0, 0, 0, 0, 0, 0}};

/// The curve of a table (the default one for a value out of range).
constexpr const IrCurve& ir_curve(IrTable t) { return t == IrTable::Webots6 ? kWebots6Curve : kWebots2022Curve; }

/// Noise-free raw value and noise fraction at a distance (m) along the ray;
/// linear between rows, the last row beyond the range.
inline void ir_lookup(const IrCurve& c, double distance, double* value, double* noise_fraction) {
  if (distance <= 0) {
    *value = c.value[0];
    *noise_fraction = c.noise[0];
    return;
  }
  if (!(distance < c.distance[c.rows - 1])) {  // beyond the last row (what a ray that meets nothing reads)
    *value = c.value[c.rows - 1];
    *noise_fraction = c.noise[c.rows - 1];
    return;
  }
  for (int k = 1; k < c.rows; ++k) {
    if (distance < c.distance[k]) {
      const double t = (distance - c.distance[k - 1]) / (c.distance[k] - c.distance[k - 1]);
      *value = c.value[k - 1] + t * (c.value[k] - c.value[k - 1]);
      *noise_fraction = c.noise[k - 1] + t * (c.noise[k] - c.noise[k - 1]);
      return;
    }
  }
  *value = c.value[c.rows - 1];
  *noise_fraction = c.noise[c.rows - 1];
}

/// The distance (m, in [0, kIRRange]) whose noise-free value is `raw`: the
/// inverse of the table's piecewise-linear curve. A value at or above the
/// first row gives 0, at or below the last row kIRRange.
inline float ir_distance(const IrCurve& c, float raw) {
  if (!(raw < static_cast<float>(c.value[0]))) return 0.0f;  // NaN too
  for (int k = 1; k < c.rows; ++k) {
    const float v1 = static_cast<float>(c.value[k]);
    if (raw > v1) {
      const float v0 = static_cast<float>(c.value[k - 1]);
      const float d0 = static_cast<float>(c.distance[k - 1]), d1 = static_cast<float>(c.distance[k]);
      return d0 + (v0 - raw) / (v0 - v1) * (d1 - d0);
    }
  }
  return static_cast<float>(kIRRange);
}

/// The spaces in which sensor vectors are clustered and looked up.
enum class SensorSpace : std::uint8_t {
  Raw = 0,       ///< raw IR values as read
  Distance = 1,  ///< 4095 (1 - d / 0.07), d the reading's distance on the table's noise-free curve
  Log = 2,       ///< 4095 ln(1 + raw) / ln(4096)
};
inline constexpr int kSensorSpaceCount = 3;

/// ln(x) for finite x > 0 with basic float operations only: x = 2^e m with
/// m in [sqrt(1/2), sqrt(2)), ln x = e ln 2 + 2 atanh((m - 1) / (m + 1)), the
/// series to s^9 (relative error below 1e-7 over the range).
inline float portable_log(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  int e = static_cast<int>((bits >> 23) & 0xFFu) - 127;
  bits = (bits & 0x007FFFFFu) | 0x3F800000u;  // m in [1, 2)
  float m;
  std::memcpy(&m, &bits, sizeof m);
  if (m > 1.41421356f) {
    m = m * 0.5f;
    ++e;
  }
  const float s = (m - 1.0f) / (m + 1.0f);
  const float s2 = s * s;
  const float series = s * (2.0f + s2 * (2.0f / 3.0f + s2 * (2.0f / 5.0f + s2 * (2.0f / 7.0f + s2 * (2.0f / 9.0f)))));
  return static_cast<float>(e) * 0.693147180559945f + series;
}

/// One reading in a sensor space (raw units in, the space's units out; every
/// space maps [0, 4095] onto [0, 4095] with near readings large).
inline float sensor_transform(SensorSpace space, const IrCurve& c, float raw) {
  switch (space) {
    case SensorSpace::Distance:
      return static_cast<float>(kIRMaxValue) * (1.0f - ir_distance(c, raw) / static_cast<float>(kIRRange));
    case SensorSpace::Log: {
      const float r = raw > 0.0f ? raw : 0.0f;
      return static_cast<float>(kIRMaxValue) * (portable_log(1.0f + r) / 8.31776616671934f);  // ln 4096
    }
    case SensorSpace::Raw:
      break;
  }
  return raw;
}

/// n readings in a sensor space (in and out may be the same array).
inline void sensor_transform(SensorSpace space, IrTable table, const float* in, float* out, long n) {
  const IrCurve& c = ir_curve(table);
  for (long k = 0; k < n; ++k) out[k] = sensor_transform(space, c, in[k]);
}

// ---- names, as configuration files and bindings spell them (evite/fields/field.hpp: option_name, option_count)

/// "raw", "distance", "log".
constexpr const char* option_name(SensorSpace s) {
  return s == SensorSpace::Distance ? "distance" : (s == SensorSpace::Log ? "log" : "raw");
}
constexpr int option_count(SensorSpace) { return kSensorSpaceCount; }
/// "webots2022", "webots6".
constexpr const char* option_name(IrTable t) { return t == IrTable::Webots6 ? "webots6" : "webots2022"; }
constexpr int option_count(IrTable) { return kIrTableCount; }

}  // namespace evite::robot
