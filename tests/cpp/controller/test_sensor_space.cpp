// The sensor space: a controller whose centres live in a transformed space
// and which is fed raw readings behaves exactly as a raw-space controller
// with the same centres fed the transformed readings, in step(), observe()
// and learn_trajectory().
#include <cstdint>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "evite/robot/ir.hpp"

using namespace evite::ctl;
namespace robot = evite::robot;

using C = Controller<12, 4, 16, 12>;

// a raw reading: each sensor somewhere on the table's range, near walls often
static void raw_reading(PortableRng& r, float out[8]) {
  for (int d = 0; d < 8; ++d) {
    const float u = r.uniform01();
    out[d] = u < 0.3f ? 4095.0f * r.uniform01() : 34.0f + 600.0f * r.uniform01();
  }
}

// centres: transformed raw readings, so that every cluster is reachable
static Status configure(C* c, ControllerParams p, SensorSpace space, IrTable table) {
  PortableRng r(7);
  float s[12 * 8], raw[8];
  for (int i = 0; i < 12; ++i) {
    raw_reading(r, raw);
    robot::sensor_transform(space, table, raw, s + 8 * i, 8);
  }
  const float m[8] = {-500, -500, 500, -500, -500, 500, 500, 500};
  float lo[8], hi[8];
  for (int k = 0; k < 8; ++k) {
    lo[k] = m[k] - 200.0f;
    hi[k] = m[k] + 200.0f;
  }
  p.lam = 16;
  p.mu = 12;
  p.babble_threshold = 3;
  return c->configure(p, 12, 4, s, m, lo, hi).status;
}

// a in the sensor space, to be fed raw readings, and b raw over the same centres, to be fed them transformed
static void configure_pair(C* a, C* b, SensorSpace space, IrTable table) {
  ControllerParams pa;
  pa.sensor_space = space;
  pa.ir_table = table;
  CHECK(configure(a, pa, space, table) == Status::Ok);
  CHECK(configure(b, ControllerParams{}, space, table) == Status::Ok);
}

TEST_CASE("transformed_controller_steps_as_raw_one_fed_transformed_readings") {
  const SensorSpace spaces[] = {SensorSpace::Distance, SensorSpace::Log};
  const IrTable tables[] = {IrTable::Webots2022, IrTable::Webots6};
  for (SensorSpace space : spaces)
    for (IrTable table : tables) {
      static C a(11), b(11);
      configure_pair(&a, &b, space, table);
      PortableRng r(5);
      int distinct = 0, last = -1;
      for (int t = 0; t < 3000; ++t) {
        float raw[8], tr[8], ma[2], mb[2];
        raw_reading(r, raw);
        robot::sensor_transform(space, table, raw, tr, 8);
        Decision da, db;
        CHECK(a.step(raw, ma, &da) == Status::Ok);
        CHECK(b.step(tr, mb, &db) == Status::Ok);
        CHECK_EQ(da.state, db.state);
        CHECK_EQ(da.action, db.action);
        CHECK(da.mode == db.mode);
        CHECK_EQ(ma[0], mb[0]);
        CHECK_EQ(ma[1], mb[1]);
        CHECK_EQ(a.classify_sensor(raw), db.state);
        if (da.state != last) ++distinct;
        last = da.state;
      }
      CHECK(distinct > 100);  // the readings visit many states, not one
      CHECK(a.mode_count(Mode::Curious) > 0);
    }
}

TEST_CASE("transformed_controller_learns_as_raw_one_fed_transformed_readings") {
  static C a(1), b(1);
  configure_pair(&a, &b, SensorSpace::Distance, IrTable::Webots2022);
  PortableRng r(3);
  constexpr int kT = 400;
  static float raw[kT * 8], tr[kT * 8], mot[kT * 2];
  for (int t = 0; t < kT; ++t) {
    raw_reading(r, raw + 8 * t);
    mot[2 * t] = 1000.0f * (2.0f * r.uniform01() - 1.0f);
    mot[2 * t + 1] = 1000.0f * (2.0f * r.uniform01() - 1.0f);
  }
  robot::sensor_transform(SensorSpace::Distance, IrTable::Webots2022, raw, tr, kT * 8);
  CHECK(a.learn_trajectory(raw, mot, kT / 2) == Status::Ok);
  CHECK(b.learn_trajectory(tr, mot, kT / 2) == Status::Ok);
  for (int t = kT / 2; t < kT; ++t) {
    CHECK(a.observe(raw + 8 * t, mot + 2 * t) == Status::Ok);
    CHECK(b.observe(tr + 8 * t, mot + 2 * t) == Status::Ok);
  }
  int filled = 0;
  for (int i = 0; i < 12; ++i) {
    CHECK_EQ(a.mu_window_size(i), b.mu_window_size(i));
    for (int j = 0; j < 4; ++j) {
      CHECK_EQ(a.window_size(i, j), b.window_size(i, j));
      for (int age = 0; age < a.window_size(i, j) && age < b.window_size(i, j); ++age)
        CHECK_EQ(a.window_state(i, j, age), b.window_state(i, j, age));
      filled += a.window_size(i, j) > 0;
    }
  }
  CHECK(filled > 10);
}

TEST_CASE("a_raw_controller_differs_from_a_transformed_one") {
  // the oracle above would pass if the option were ignored: check it is not
  static C a(11), b(11);
  configure_pair(&a, &b, SensorSpace::Distance, IrTable::Webots2022);
  PortableRng r(5);
  int differ = 0;
  for (int t = 0; t < 500; ++t) {
    float raw[8];
    raw_reading(r, raw);
    differ += a.classify_sensor(raw) != b.classify_sensor(raw);
  }
  CHECK(differ > 50);
}

TEST_CASE("out_of_range_options_are_refused") {
  static C c(1);
  ControllerParams p;
  p.sensor_space = static_cast<SensorSpace>(3);
  CHECK(configure(&c, p, SensorSpace::Raw, IrTable::Webots2022) == Status::BadParameter);
  p = ControllerParams{};
  p.ir_table = static_cast<IrTable>(2);
  CHECK(configure(&c, p, SensorSpace::Raw, IrTable::Webots2022) == Status::BadParameter);
  p = ControllerParams{};
  p.babble_test = static_cast<BabbleTest>(3);
  CHECK(configure(&c, p, SensorSpace::Raw, IrTable::Webots2022) == Status::BadParameter);
  p = ControllerParams{};
  p.motor_vector = static_cast<MotorVector>(2);
  CHECK(configure(&c, p, SensorSpace::Raw, IrTable::Webots2022) == Status::BadParameter);
}

TEST_MAIN()
