// The world's IR table: webots6 readings follow its noise-free curve at
// known distances, and the default table stays the R2022 one.
#include <cmath>
#include <string>

#include "check.hpp"
#include "sim/world.hpp"

using namespace evite::sim;

static Arena box() {
  // one wall along x = 0.3 facing a robot that looks at it
  Arena a;
  a.name = "wall";
  a.xmin = 0, a.ymin = 0, a.xmax = 0.6, a.ymax = 0.6;
  a.grid = 100;
  a.walls = {{0.3, 0.0, 0.3, 0.6}};
  a.start = Pose{0.1, 0.3, 0.0};
  return a;
}

TEST_CASE("webots6 readings are its table's values, noise-free") {
  const Arena a = box();
  WorldDef d;
  d.world.ir_table = evite::robot::IrTable::Webots6;
  World w(a, d);
  const int r = w.add_robot(Pose{0.3 - 0.037 - 0.02, 0.3, 0.0});  // the disk 2 cm from the wall
  const auto dist = w.ray_distances(r);
  const auto s1 = w.sense(r), s2 = w.sense(r);
  for (int k = 0; k < 8; ++k) {
    double v, f;
    evite::robot::ir_lookup(evite::robot::kWebots6Curve, dist[k], &v, &f);
    CHECK(std::fabs(s1[k] - v) < 1e-3);
    CHECK(s1[k] == s2[k]);  // no noise
  }
  // ps0 sits 3 cm ahead of the centre and looks 17 degrees off the wall's normal: 2.82 cm to the
  // wall, between the 0.02 m (676) and 0.03 m (306) rows
  CHECK(std::fabs(dist[0] - 0.027 / std::cos(17.0 * M_PI / 180.0)) < 1e-4);
  const double t = (dist[0] - 0.02) / 0.01;
  CHECK(std::fabs(s1[0] - (676.0 + t * (306.0 - 676.0))) < 1e-2);
  // far sensors read the last row
  CHECK(std::fabs(s1[3] - 34.0f) < 1e-3);
}

TEST_CASE("the default table is Webots R2022 with its noise") {
  const Arena a = box();
  World w(a, WorldDef{});
  const int r = w.add_robot(Pose{0.1, 0.3, M_PI});  // back to the wall, nothing ahead
  const auto s1 = w.sense(r), s2 = w.sense(r);
  CHECK(std::fabs(s1[0] - 67.19f) < 20.0f);
  CHECK(s1[0] != s2[0]);  // noisy
}

TEST_MAIN()
