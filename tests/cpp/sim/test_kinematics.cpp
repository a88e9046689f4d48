// Kinematics: the differential drive moves and turns at the rates the wheels give.
#include <cmath>

#include "check.hpp"
#include "rooms.hpp"
#include "sim/world.hpp"

using namespace evite::sim;
using evite_test::open_room;

TEST_CASE("both wheels at 1000 steps/s for 1 s move 0.129 m straight") {
  WorldDef def;
  def.world.motor_noise = 0;
  def.world.time_step = 1.0 / 32;  // 32 steps make exactly 1 s
  World w(open_room(), def);
  w.add_robot(Pose{0, 0, 0.7});
  for (int t = 0; t < 32; ++t) {
    w.set_wheels(0, 1000, 1000);
    w.step();
  }
  const Pose p = w.pose(0);
  const double expected = 6.283185307179586 * 0.0205;  // one wheel revolution
  CHECK_NEAR(std::hypot(p.x, p.y), expected, 1e-4);
  CHECK_NEAR(std::atan2(p.y, p.x), 0.7, 1e-4);
  CHECK_NEAR(p.theta, 0.7, 1e-5);
}

TEST_CASE("opposite wheel speeds turn in place at 2 v / axle") {
  WorldDef def;
  def.world.motor_noise = 0;
  World w(open_room(), def);
  w.add_robot(Pose{0.1, -0.2, 0});
  const int steps = 10;
  for (int t = 0; t < steps; ++t) {
    w.set_wheels(0, -500, 500);
    w.step();
  }
  const Pose p = w.pose(0);
  const double v = 500 * 6.283185307179586 / 1000 * 0.0205;
  CHECK_NEAR(p.theta, 2 * v / 0.052 * steps * def.world.time_step, 1e-4);
  CHECK_NEAR(p.x, 0.1, 1e-5);
  CHECK_NEAR(p.y, -0.2, 1e-5);
}

TEST_CASE("motor noise makes identical commands give different paths, same seed the same path") {
  auto run = [](uint64_t seed) {
    WorldDef def;
    def.seed = seed;
    World w(open_room(), def);
    w.add_robot(Pose{});
    for (int t = 0; t < 200; ++t) {
      w.set_wheels(0, 800, 800);
      w.step();
    }
    return w.pose(0);
  };
  const Pose a = run(1), b = run(1), c = run(2);
  CHECK(a.x == b.x && a.y == b.y && a.theta == b.theta);
  CHECK(a.theta != c.theta);
  CHECK(std::fabs(a.theta) > 1e-4);
}

TEST_CASE("wheel speeds are clamped to 1000 steps/s") {
  WorldDef def;
  def.world.motor_noise = 0;
  World w(open_room(), def);
  w.add_robot(Pose{});
  w.set_wheels(0, 5000, 5000);
  w.step();
  CHECK_NEAR(w.pose(0).x, 6.283185307179586 * 0.0205 * def.world.time_step, 1e-6);
}

TEST_CASE("a wheel speed that is not finite is refused, either wheel") {
  World w(open_room(), WorldDef{});
  w.add_robot(Pose{});
  const double nan = std::nan("");
  CHECK_THROWS_WITH(w.set_wheels(0, nan, 0), "finite");
  CHECK_THROWS_WITH(w.set_wheels(0, 0, nan), "finite");
  CHECK_THROWS_WITH(w.set_wheels(0, 0, INFINITY), "finite");
}

TEST_CASE("solver iterations below 1 are refused, each alone, and 1 is taken") {
  for (int k = 0; k < 2; ++k) {
    WorldDef def;
    (k == 0 ? def.velocity_iterations : def.position_iterations) = 0;
    CHECK_THROWS_WITH(World(open_room(), def), "must be >= 1");
    (k == 0 ? def.velocity_iterations : def.position_iterations) = 1;
    World w(open_room(), def);  // the smallest count is a world
    CHECK(w.num_robots() == 0);
  }
}

TEST_CASE("a robot index is refused below 0 and at the robot count") {
  World w(open_room(), WorldDef{});
  w.add_robot(Pose{});
  w.add_robot(Pose{0.5, 0, 0});
  CHECK_THROWS_WITH(w.set_wheels(2, 0, 0), "robot index 2 not in [0, 2)");
  CHECK_THROWS_WITH(w.set_wheels(-1, 0, 0), "robot index -1 not in [0, 2)");
  w.set_wheels(1, 100, 100);  // the last index is a robot
}

TEST_CASE("a speed below minus the limit is clamped to minus the limit, and each step is counted") {
  WorldDef def;
  def.world.motor_noise = 0;
  World w(open_room(), def);
  w.add_robot(Pose{});
  CHECK(w.steps() == 0);
  w.set_wheels(0, -5000, -5000);
  w.step();
  CHECK_NEAR(w.pose(0).x, -6.283185307179586 * 0.0205 * def.world.time_step, 1e-6);
  for (int t = 2; t <= 5; ++t) {
    w.step();
    CHECK(w.steps() == t);
  }
}

TEST_CASE("without motor noise a step draws nothing from the robot's stream: the IR noise goes on as if unstepped") {
  WorldDef def;
  def.world.motor_noise = 0;  // the IR noise on (its default)
  Arena a = open_room();
  a.start = Pose{1.93, 0, 0};  // a wall in range of the front sensors: noisy readings
  World stepped(a, def), still(a, def);
  stepped.add_robot();
  still.add_robot();
  for (int t = 0; t < 20; ++t) {
    const IRReading x = stepped.sense(0), y = still.sense(0);
    CHECK(x == y);
    stepped.set_wheels(0, 0, 0);
    stepped.step();  // wheels at rest: the robot stays where it is
  }
  CHECK(stepped.pose(0).x == still.pose(0).x);
}

TEST_MAIN()
