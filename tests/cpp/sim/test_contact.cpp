// Contact models: a robot driven into a wall at 45 degrees slides along it
// under slide and stays put under grip; no model lets the disk into a wall.
#include <cmath>
#include <cstdio>
#include <string>

#include "check.hpp"
#include "sim/world.hpp"

using namespace evite::sim;

// the distance one step of the default length at full speed covers, plus 0.3 mm (as in test_walls)
static const double kOneStep = epuck::kMaxSpeed * epuck::kRadPerStep * epuck::kWheelRadius * WorldOptions{}.time_step + 0.0003;

static Arena open_box() {
  Arena a;
  a.name = "box";
  a.xmin = 0, a.ymin = 0, a.xmax = 1, a.ymax = 1;
  a.grid = 100;
  a.walls = {{0, 0, 1, 0}, {1, 0, 1, 1}, {1, 1, 0, 1}, {0, 1, 0, 0}};
  a.start = Pose{0.5, 0.5, 0};
  return a;
}

struct Drive {
  double along = 0;    // m travelled along the wall (x) after the first contact
  double heading = 0;  // rad turned after the first contact
  double min_gap = 1;  // closest centre-to-wall distance, m
  int contacts = 0;
};

// a robot 6 cm from the bottom wall heads into it at -45 degrees, wheels at full speed
static Drive drive_into_wall(Contact model, int steps = 200) {
  const Arena a = open_box();
  WorldDef def;
  def.world.motor_noise = 0.0;
  def.world.contact = model;
  World w(a, def);
  w.add_robot(Pose{0.3, 0.037 + 0.06, -M_PI / 4});
  Drive out;
  Pose first{};
  for (int t = 0; t < steps; ++t) {
    w.set_wheels(0, 1000, 1000);
    w.step();
    const Pose p = w.pose(0);
    if (w.in_contact(0) && out.contacts++ == 0) first = p;
    out.min_gap = std::fmin(out.min_gap, distance_to_walls(a, p.x, p.y));
  }
  const Pose end = w.pose(0);
  out.along = end.x - first.x;
  out.heading = end.theta - first.theta;
  return out;
}

TEST_CASE("at 45 degrees into a wall, slide slides along it and grip does not") {
  const Drive slide = drive_into_wall(Contact::Slide), grip = drive_into_wall(Contact::Grip);
  const Drive friction = drive_into_wall(Contact::Friction);
  std::printf("  along the wall after contact: slide %.4f m, grip %.4f m, friction %.4f m (turned %.3f rad)\n",
              slide.along, grip.along, friction.along, friction.heading);
  CHECK(slide.contacts > 100 && grip.contacts > 100);
  // full speed is 0.129 m/s; at 45 degrees the wall leaves cos 45 of it: about 0.09 m/s for ~5 s
  CHECK(slide.along > 0.2);
  CHECK(std::fabs(grip.along) < 0.002);
  CHECK(std::fabs(slide.heading) < 1e-6 && std::fabs(grip.heading) < 1e-6);  // nothing turns the disk
  for (const Drive& d : {slide, grip, friction}) CHECK(d.min_gap > epuck::kBodyRadius - kOneStep);
}

TEST_CASE("grip keeps motion along the heading: backing away and driving along a wall") {
  const Arena a = open_box();
  WorldDef def;
  def.world.motor_noise = 0.0;
  def.world.contact = Contact::Grip;
  World w(a, def);
  w.add_robot(Pose{0.3, 0.037 + 0.01, -M_PI / 4});
  for (int t = 0; t < 40; ++t) {
    w.set_wheels(0, 1000, 1000);
    w.step();
  }
  const Pose stuck = w.pose(0);
  for (int t = 0; t < 40; ++t) {
    w.set_wheels(0, -1000, -1000);
    w.step();
  }
  const Pose back = w.pose(0);
  // 40 steps of 4.1 mm straight back along the heading
  CHECK(std::hypot(back.x - stuck.x, back.y - stuck.y) > 0.15);
  CHECK(std::fabs(std::atan2(back.y - stuck.y, back.x - stuck.x) - 3 * M_PI / 4) < 0.01);
  // touching the wall while driving parallel to it is no obstacle
  w.reset_robot(0, Pose{0.3, 0.037 + 0.0001, 0.0});
  const Pose p0 = w.pose(0);
  for (int t = 0; t < 20; ++t) {
    w.set_wheels(0, 1000, 1000);
    w.step();
  }
  CHECK(w.pose(0).x - p0.x > 0.07);
}

TEST_CASE("no contact model lets the disk into a wall of easy") {
  const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/easy.arena");
  int trials = 0;
  for (Contact model : {Contact::Slide, Contact::Grip, Contact::Friction})
    for (size_t k = 0; k < a.walls.size(); ++k) {
      const Segment& s = a.walls[k];
      const double len = std::hypot(s.x2 - s.x1, s.y2 - s.y1);
      const double nx = -(s.y2 - s.y1) / len, ny = (s.x2 - s.x1) / len;
      for (double side : {-1.0, 1.0})
        for (double skew : {0.2, 0.8}) {
          const double px = 0.5 * (s.x1 + s.x2) + side * 0.05 * nx, py = 0.5 * (s.y1 + s.y2) + side * 0.05 * ny;
          if (px < a.xmin || px > a.xmax || py < a.ymin || py > a.ymax) continue;
          if (distance_to_walls(a, px, py) < epuck::kBodyRadius + 0.002) continue;
          WorldDef def;
          def.seed = k;
          def.world.contact = model;
          World w(a, def);
          w.add_robot(Pose{px, py, std::atan2(-side * ny, -side * nx) + skew});
          ++trials;
          double min_gap = 1;
          for (int t = 0; t < 300; ++t) {
            w.set_wheels(0, 1000, t % 50 < 25 ? 1000 : 600);
            w.step();
            const Pose p = w.pose(0);
            min_gap = std::fmin(min_gap, distance_to_walls(a, p.x, p.y));
          }
          if (!(min_gap > epuck::kBodyRadius - kOneStep))
            std::printf("  %s wall %zu: closest approach %.4f m\n", option_name(model), k, min_gap);
          CHECK(min_gap > epuck::kBodyRadius - kOneStep);
        }
    }
  CHECK(trials > 30);
}

TEST_CASE("bad contact parameters are refused") {
  const Arena a = open_box();
  WorldDef def;
  def.world.wall_friction = -0.1;
  CHECK_THROWS_WITH(World(a, def), "wall_friction must be >= 0");
  def = WorldDef{};
  def.world.contact = static_cast<Contact>(3);
  CHECK_THROWS_WITH(World(a, def), "contact must be one of slide, grip, friction, got 3");
}

TEST_MAIN()
