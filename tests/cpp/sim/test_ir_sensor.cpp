// IR: a wall at known distances in front of each sensor reads the lookup table's value.
#include <cmath>

#include "check.hpp"
#include "sim/world.hpp"

using namespace evite::sim;

// a 4 m square room with one extra wall perpendicular to sensor k's ray, at distance d from the sensor
static Arena room_with_wall(int k, double d, Pose robot) {
  Arena a;
  a.name = "ir";
  a.xmin = -2, a.ymin = -2, a.xmax = 2, a.ymax = 2;
  a.walls = {{-2, -2, 2, -2}, {2, -2, 2, 2}, {2, 2, -2, 2}, {-2, 2, -2, -2}};
  const auto& m = epuck::kIRMounts[k];
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  const double sx = robot.x + c * m.x - s * m.y, sy = robot.y + s * m.x + c * m.y;
  const double ang = robot.theta + m.angle * M_PI / 180.0;
  const double hx = sx + d * std::cos(ang), hy = sy + d * std::sin(ang);
  const double tx = -std::sin(ang), ty = std::cos(ang);  // along the wall
  a.walls.push_back({hx - 0.01 * tx, hy - 0.01 * ty, hx + 0.01 * tx, hy + 0.01 * ty});
  a.start = robot;
  return a;
}

TEST_CASE("each sensor reads the table at the table's distances (mean of noisy reads)") {
  const Pose robot{0.0, 0.0, 0.3};
  for (int k = 0; k < epuck::kNumIR; ++k)
    for (int row = 1; row < epuck::kIRRows - 1; ++row) {
      const double d = epuck::kIRDistance[row];
      Arena a = room_with_wall(k, d, robot);
      World w(a, WorldDef{});
      w.add_robot(robot);
      CHECK_NEAR(w.ray_distances(0)[k], d, 1e-4);
      const int n = 400;
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += w.sense(0)[k];
      const double expected = epuck::kIRValue[row];
      const double band = 5.0 * epuck::kIRNoise[row] * expected / std::sqrt(double(n)) + 2.0;  // 2 raw units for float rounding
      CHECK_NEAR(sum / n, expected, band);
    }
}

// the mean and the std of sensor 0's readings over 4000 senses of a robot at `robot`, a wall 3 cm ahead of it
struct Spread {
  double mean, sd;
};
static Spread sensor0_at_3cm(const Pose& robot, const WorldDef& def) {
  World w(room_with_wall(0, 0.03, robot), def);
  w.add_robot(robot);
  const int n = 4000;
  double s1 = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = w.sense(0)[0];
    s1 += v;
    s2 += v * v;
  }
  return {s1 / n, std::sqrt(s2 / n - (s1 / n) * (s1 / n))};
}

TEST_CASE("the noise has the table's spread at 3 cm") {
  const auto [mean, sd] = sensor0_at_3cm(Pose{0.0, 0.0, 0.0}, WorldDef{});
  CHECK_NEAR(mean, 234.93, 1.0);
  CHECK_NEAR(sd, 0.0241 * 234.93, 0.1 * 0.0241 * 234.93);
}

TEST_CASE("nothing in range reads the ambient value") {
  Arena a = room_with_wall(0, 1.0, Pose{});
  World w(a, WorldDef{});
  w.add_robot(Pose{});
  for (int k = 0; k < epuck::kNumIR; ++k) {
    double sum = 0;
    for (int i = 0; i < 200; ++i) sum += w.sense(0)[k];
    CHECK_NEAR(sum / 200, 67.19, 1.0);
  }
}

TEST_CASE("interpolation between rows is linear") {
  double v, f;
  epuck::ir_lookup(0.025, &v, &f);
  CHECK_NEAR(v, 0.5 * (383.84 + 234.93), 1e-9);
  CHECK_NEAR(f, 0.5 * (0.01472 + 0.0241), 1e-12);
  epuck::ir_lookup(0.5, &v, &f);
  CHECK_NEAR(v, 67.19, 1e-12);
}

TEST_CASE("another robot is seen like a wall") {
  Arena a = room_with_wall(0, 1.0, Pose{});
  World w(a, WorldDef{});
  w.add_robot(Pose{0, 0, 0});
  // a robot straight ahead: its disk 2 cm beyond ps0's ray origin region
  w.add_robot(Pose{0.037 + 0.037 + 0.02, 0.0, 0});
  const auto d = w.ray_distances(0);
  CHECK(d[0] < 0.07);
  CHECK(d[7] < 0.07);
  CHECK(d[3] >= 0.07 - 1e-9);
}

TEST_CASE("the noise's spread scales with ir_noise_scale") {
  auto spread = [](double scale) {
    WorldDef def;
    def.world.ir_noise_scale = scale;
    return sensor0_at_3cm(Pose{0.0, 0.0, 0.0}, def).sd;
  };
  const double table = 0.0241 * 234.93;  // the table's spread at 3 cm, scale 1
  CHECK_NEAR(spread(0.5), 0.5 * table, 0.1 * 0.5 * table);
  CHECK_NEAR(spread(2.0), 2.0 * table, 0.1 * 2.0 * table);
}

TEST_MAIN()
