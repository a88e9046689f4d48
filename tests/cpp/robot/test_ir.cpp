// The IR tables' inverse and the sensor spaces, against the tables' own rows,
// their midpoints, and the closed forms of each space.
#include <cmath>

#include "check.hpp"
#include "evite/robot/ir.hpp"

using namespace evite::robot;

static const IrTable kTables[] = {IrTable::Webots2022, IrTable::Webots6};

TEST_CASE("inverse_gives_each_row_distance_at_its_value") {
  for (IrTable t : kTables) {
    const IrCurve& c = ir_curve(t);
    for (int k = 0; k < c.rows; ++k)
      CHECK_NEAR(ir_distance(c, static_cast<float>(c.value[k])), c.distance[k], 1e-7);
  }
}

TEST_CASE("inverse_of_a_midpoint_value_is_the_midpoint_distance") {
  // the curve is linear between rows: half-way in value is half-way in distance
  for (IrTable t : kTables) {
    const IrCurve& c = ir_curve(t);
    for (int k = 1; k < c.rows; ++k) {
      const double v = 0.5 * (c.value[k - 1] + c.value[k]);
      CHECK_NEAR(ir_distance(c, static_cast<float>(v)), 0.5 * (c.distance[k - 1] + c.distance[k]), 2e-6);
    }
  }
}

TEST_CASE("inverse_undoes_the_lookup_over_the_range") {
  for (IrTable t : kTables) {
    const IrCurve& c = ir_curve(t);
    for (int n = 0; n <= 700; ++n) {
      const double d = 0.0001 * n;  // 0 .. 0.07 m
      double v, f;
      ir_lookup(c, d, &v, &f);
      CHECK_NEAR(ir_distance(c, static_cast<float>(v)), d, 2e-6);
    }
  }
}

TEST_CASE("inverse_clamps_outside_the_table") {
  for (IrTable t : kTables) {
    const IrCurve& c = ir_curve(t);
    CHECK_EQ(ir_distance(c, 4095.0f), 0.0f);
    CHECK_EQ(ir_distance(c, 5000.0f), 0.0f);
    CHECK_EQ(ir_distance(c, static_cast<float>(c.value[c.rows - 1])), static_cast<float>(kIRRange));
    CHECK_EQ(ir_distance(c, 0.0f), static_cast<float>(kIRRange));
  }
}

TEST_CASE("tables_decrease_strictly_and_webots6_is_noise_free") {
  for (IrTable t : kTables) {
    const IrCurve& c = ir_curve(t);
    CHECK_EQ(c.distance[0], 0.0);
    CHECK_EQ(c.distance[c.rows - 1], kIRRange);
    CHECK_EQ(c.value[0], 4095.0);
    for (int k = 1; k < c.rows; ++k) CHECK(c.value[k] < c.value[k - 1] && c.distance[k] > c.distance[k - 1]);
  }
  for (int k = 0; k < kWebots6Curve.rows; ++k) CHECK_EQ(kWebots6Curve.noise[k], 0.0);
  CHECK_EQ(kWebots6Curve.value[3], 676.0);  // 0.02 m
}

TEST_CASE("every_space_is_monotone_in_the_raw_value") {
  // near stays large: a larger raw value never maps to a smaller one
  const SensorSpace spaces[] = {SensorSpace::Raw, SensorSpace::Distance, SensorSpace::Log};
  for (IrTable t : kTables)
    for (SensorSpace s : spaces) {
      float prev = sensor_transform(s, ir_curve(t), 0.0f);
      for (int n = 1; n <= 4095 * 4; ++n) {
        const float v = sensor_transform(s, ir_curve(t), 0.25f * static_cast<float>(n));
        CHECK(v >= prev);
        prev = v;
      }
      CHECK_NEAR(sensor_transform(s, ir_curve(t), 4095.0f), 4095.0, 2e-3);
    }
}

TEST_CASE("distance_space_is_linear_in_distance") {
  for (IrTable t : kTables) {
    const IrCurve& c = ir_curve(t);
    for (int k = 0; k < c.rows; ++k)
      CHECK_NEAR(sensor_transform(SensorSpace::Distance, c, static_cast<float>(c.value[k])),
                 4095.0 * (1.0 - c.distance[k] / 0.07), 2e-3);
  }
}

TEST_CASE("log_space_matches_the_closed_form") {
  for (int n = 0; n <= 4095; ++n) {
    const double raw = n;
    CHECK_NEAR(sensor_transform(SensorSpace::Log, kWebots2022Curve, static_cast<float>(raw)),
               4095.0 * std::log1p(raw) / std::log(4096.0), 2e-3);
  }
  CHECK_EQ(sensor_transform(SensorSpace::Log, kWebots2022Curve, -3.0f), 0.0f);  // negative readings as 0
}

TEST_CASE("portable_log_is_accurate") {
  for (double x = 1.0; x < 5000.0; x *= 1.01)
    CHECK_NEAR(portable_log(static_cast<float>(x)), std::log(static_cast<double>(static_cast<float>(x))), 1e-6 * std::log(x) + 1e-7);
}

TEST_MAIN()
