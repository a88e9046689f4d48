// Walls: a robot driven into each wall of each arena, from both sides, never crosses it.
#include <cmath>
#include <string>

#include "check.hpp"
#include "sim/world.hpp"

using namespace evite::sim;

// the distance one step of the default length at full speed covers, plus 0.3 mm
static const double kOneStep = epuck::kMaxSpeed * epuck::kRadPerStep * epuck::kWheelRadius * WorldOptions{}.time_step + 0.0003;

// does the centre's path from a to b cross the wall?
static bool crosses(const Pose& a, const Pose& b, const Segment& s) {
  auto orient = [](double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  };
  const double d1 = orient(s.x1, s.y1, s.x2, s.y2, a.x, a.y), d2 = orient(s.x1, s.y1, s.x2, s.y2, b.x, b.y);
  const double d3 = orient(a.x, a.y, b.x, b.y, s.x1, s.y1), d4 = orient(a.x, a.y, b.x, b.y, s.x2, s.y2);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0;
}

TEST_CASE("no robot passes through any wall of the shipped arenas") {
  int trials = 0;
  for (const char* name : {"easy", "graph", "maze"}) {
    const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/" + name + ".arena");
    for (size_t k = 0; k < a.walls.size(); ++k) {
      const Segment& s = a.walls[k];
      const double len = std::hypot(s.x2 - s.x1, s.y2 - s.y1);
      const double nx = -(s.y2 - s.y1) / len, ny = (s.x2 - s.x1) / len;
      for (double along : {0.3, 0.5, 0.7})
        for (double side : {-1.0, 1.0}) {
          const double mx = s.x1 + along * (s.x2 - s.x1), my = s.y1 + along * (s.y2 - s.y1);
          const double px = mx + side * 0.05 * nx, py = my + side * 0.05 * ny;
          if (px < a.xmin || px > a.xmax || py < a.ymin || py > a.ymax) continue;
          if (distance_to_walls(a, px, py) < epuck::kBodyRadius + 0.002) continue;  // no room here
          // face the wall, slightly askew, and push at full speed
          const double heading = std::atan2(-side * ny, -side * nx) + 0.2;
          WorldDef def;
          def.seed = k;
          World w(a, def);
          w.add_robot(Pose{px, py, heading});
          ++trials;
          double min_gap = 1;
          Pose prev = w.pose(0);
          for (int t = 0; t < 400; ++t) {
            w.set_wheels(0, 1000, 1000);
            w.step();
            const Pose p = w.pose(0);
            for (const Segment& wall : a.walls) CHECK(!crosses(prev, p, wall));
            min_gap = std::fmin(min_gap, distance_to_walls(a, p.x, p.y));
            prev = p;
          }
          // discrete steps let the disk overlap a wall by at most one step's travel before the
          // contact pushes it out; crossing would put its centre on the far side (gap < 0)
          if (!(min_gap > epuck::kBodyRadius - kOneStep))
            std::printf("  %s wall %zu side %+.0f: closest approach %.4f m\n", name, k, side, min_gap);
          CHECK(min_gap > epuck::kBodyRadius - kOneStep);
        }
    }
  }
  CHECK(trials > 50);
}

TEST_MAIN()
