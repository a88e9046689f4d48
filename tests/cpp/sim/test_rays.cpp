// Rays: the grid of walls and the ray casts give Box2D's own fractions, bit for bit, on rays from anywhere in
// every shipped arena (aimed at random, at the walls' end points and along the walls), and on disks.
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <cstring>
#include <string>
#include <vector>

#include "check.hpp"
#include "sim/rays.hpp"
#include "sim/runner.hpp"
#include "sim/rng.hpp"
#include "sim/world.hpp"

using namespace evite::sim;

static constexpr double kScale = kBox2DUnitsPerMetre;
static constexpr double kReach = epuck::kBodyRadius + epuck::kIRRange;

static bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Box2D's answer: every wall as a two-sided edge fixture of one static body, each tested, the nearest hit kept
struct Box2DWalls {
  b2World world{b2Vec2(0, 0)};
  std::vector<b2Fixture*> edges;
  explicit Box2DWalls(const Arena& a) {
    b2BodyDef bd;
    b2Body* body = world.CreateBody(&bd);
    for (const Segment& s : a.walls) {
      b2EdgeShape e;
      e.SetTwoSided(b2Vec2(float(s.x1 * kScale), float(s.y1 * kScale)), b2Vec2(float(s.x2 * kScale), float(s.y2 * kScale)));
      edges.push_back(body->CreateFixture(&e, 0.0f));
    }
  }
  float cast(const Ray& r) const {
    b2RayCastInput in;
    in.p1.Set(r.p1x, r.p1y);
    in.p2.Set(r.p2x, r.p2y);
    in.maxFraction = 1.0f;
    for (b2Fixture* f : edges) {
      b2RayCastOutput hit;
      if (f->RayCast(&hit, in, 0) && hit.fraction < in.maxFraction) in.maxFraction = hit.fraction;
    }
    return in.maxFraction;
  }
};

// a ray of the IR range from (x, y) metres towards angle a
static Ray ray_from(double x, double y, double a) {
  return Ray{float(x * kScale), float(y * kScale), float((x + std::cos(a) * epuck::kIRRange) * kScale),
             float((y + std::sin(a) * epuck::kIRRange) * kScale)};
}

TEST_CASE("wall rays give Box2D's fraction, bit for bit, in every shipped arena") {
  int hits = 0, tested = 0;
  for (const char* name : {"easy", "graph", "maze", "field"}) {
    const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/" + name + ".arena");
    const WallRays rays(a, kScale, kReach);
    const Box2DWalls box2d(a);
    CHECK_EQ(rays.num_walls(), int(a.walls.size()));
    WorldRng rng(7);
    for (int k = 0; k < 60000; ++k) {
      // a robot's centre anywhere in the bounds, a sensor within the disk, and the ray from it
      const double cx = a.xmin + (a.xmax - a.xmin) * rng.uniform(), cy = a.ymin + (a.ymax - a.ymin) * rng.uniform();
      const double r = epuck::kBodyRadius * rng.uniform(), b = 2 * M_PI * rng.uniform();
      const double sx = cx + r * std::cos(b), sy = cy + r * std::sin(b);
      double angle = 2 * M_PI * rng.uniform();
      const int kind = k % 3;
      if (kind > 0 && !a.walls.empty()) {
        // aimed exactly at a wall's end point, or along the wall
        const Segment& w = a.walls[size_t(rng.uniform() * double(a.walls.size())) % a.walls.size()];
        angle = kind == 1 ? std::atan2(w.y1 - sy, w.x1 - sx) : std::atan2(w.y2 - w.y1, w.x2 - w.x1);
      }
      Ray ray = ray_from(sx, sy, angle);
      const float expect = box2d.cast(ray);
      rays.cast(cx, cy, &ray);
      ++tested;
      hits += expect < 1.0f;
      if (!same_bits(ray.max_fraction, expect)) {
        std::printf("  %s: ray from (%.9g, %.9g) at %.9g rad: %.9g, Box2D %.9g\n", name, sx, sy, angle,
                    double(ray.max_fraction), double(expect));
        CHECK(same_bits(ray.max_fraction, expect));
        return;
      }
    }
  }
  std::printf("  %d rays, %d of them meeting a wall\n", tested, hits);
  CHECK(hits > tested / 8);  // the rays do meet walls (a fifth of them here)
}

TEST_CASE("in an arena of 40 m the grid's squares grow, and rays still give Box2D's fraction") {
  // 2 cm squares would be 2,000 a side: the grid caps them at 256 and each square lists more walls
  Arena a;
  a.xmin = a.ymin = 0;
  a.xmax = a.ymax = 40;
  a.walls = {{0, 0, 40, 0}, {40, 0, 40, 40}, {40, 40, 0, 40}, {0, 40, 0, 0}};
  WorldRng rng(3);
  for (int k = 0; k < 60; ++k) {  // short walls scattered over it, some crossing
    const double x = 40 * rng.uniform(), y = 40 * rng.uniform(), b = 2 * M_PI * rng.uniform();
    a.walls.push_back({x, y, x + 0.3 * std::cos(b), y + 0.3 * std::sin(b)});
  }
  const WallRays rays(a, kScale, kReach);
  const Box2DWalls box2d(a);
  int hits = 0;
  for (int k = 0; k < 40000; ++k) {
    // rays from near a wall's end points, aimed anywhere
    const Segment& w = a.walls[size_t(rng.uniform() * double(a.walls.size())) % a.walls.size()];
    const double cx = w.x1 + 0.2 * (rng.uniform() - 0.5), cy = w.y1 + 0.2 * (rng.uniform() - 0.5);
    const double r = epuck::kBodyRadius * rng.uniform(), b = 2 * M_PI * rng.uniform();
    Ray ray = ray_from(cx + r * std::cos(b), cy + r * std::sin(b), 2 * M_PI * rng.uniform());
    const float expect = box2d.cast(ray);
    rays.cast(cx, cy, &ray);
    hits += expect < 1.0f;
    CHECK(same_bits(ray.max_fraction, expect));
    if (!same_bits(ray.max_fraction, expect)) return;
  }
  CHECK(hits > 2000);
}

TEST_CASE("disk rays give b2CircleShape::RayCast's fraction, bit for bit, as the nearest-hit loop keeps it") {
  b2CircleShape disk;
  disk.m_radius = float(epuck::kBodyRadius * kScale);
  WorldRng rng(11);
  int hits = 0;
  for (int k = 0; k < 100000; ++k) {
    const double x = 0.3 * rng.uniform(), y = 0.3 * rng.uniform(), a = 2 * M_PI * rng.uniform();
    // a disk near the ray's start, sometimes touching or around it
    const double d = 0.15 * rng.uniform(), b = 2 * M_PI * rng.uniform();
    b2Transform xf;
    xf.Set(b2Vec2(float((x + d * std::cos(b)) * kScale), float((y + d * std::sin(b)) * kScale)), float(rng.uniform()));
    Ray ray = ray_from(x, y, a);
    ray.max_fraction = k % 2 ? 1.0f : float(rng.uniform());  // a nearer hit already found, or none
    b2RayCastInput in;
    in.p1.Set(ray.p1x, ray.p1y);
    in.p2.Set(ray.p2x, ray.p2y);
    in.maxFraction = ray.max_fraction;
    b2RayCastOutput out;
    float expect = ray.max_fraction;
    if (disk.RayCast(&out, in, xf, 0) && out.fraction < expect) expect = out.fraction;
    cast_circle(xf.p.x, xf.p.y, disk.m_radius, &ray);
    hits += expect < in.maxFraction;
    if (!same_bits(ray.max_fraction, expect)) {
      CHECK(same_bits(ray.max_fraction, expect));
      return;
    }
  }
  std::printf("  %d of 100000 disk rays shortened\n", hits);
  CHECK(hits > 5000);
}

TEST_CASE("many robots: the robot grid gives the readings and paths that testing every robot gives, bit for bit") {
  const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/field.arena");
  // crowded: 60 robots in the 2 m field, so that rays meet disks often and the grid's squares hold several robots
  const std::vector<Pose> poses = scatter_poses(a, 60, 3);
  WorldDef def;
  def.seed = 5;
  World grid(a, def), every(a, def);
  every.use_robot_grid(false);
  for (const Pose& p : poses) {
    grid.add_robot(p);
    every.add_robot(p);
  }
  std::vector<BraitenbergController> c1(poses.size()), c2(poses.size());
  int short_rays = 0;  // rays that met a wall or a robot
  for (int t = 0; t < 400; ++t) {
    for (int r = 0; r < grid.num_robots(); ++r) {
      float a1[epuck::kNumIR], a2[epuck::kNumIR], w1[2], w2[2];
      double d1[epuck::kNumIR], d2[epuck::kNumIR];
      grid.sense(r, a1, d1);
      every.sense(r, a2, d2);
      CHECK(std::memcmp(a1, a2, sizeof a1) == 0 && std::memcmp(d1, d2, sizeof d1) == 0);
      for (double d : d1) short_rays += d < epuck::kIRRange;
      c1[size_t(r)].act(a1, w1);
      c2[size_t(r)].act(a2, w2);
      grid.set_wheels(r, w1[0], w1[1]);
      every.set_wheels(r, w2[0], w2[1]);
    }
    grid.step();
    every.step();
  }
  for (int r = 0; r < grid.num_robots(); ++r) {
    const Pose p = grid.pose(r), q = every.pose(r);
    CHECK(p.x == q.x && p.y == q.y && p.theta == q.theta);
  }
  std::printf("  %d of %d rays met a wall or a robot\n", short_rays, 400 * 60 * 8);
  CHECK(short_rays > 400 * 60 * 8 / 20);
}

TEST_CASE("a point outside the grid tests every wall") {
  const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/maze.arena");
  const WallRays rays(a, kScale, kReach);
  const int* first = nullptr;
  CHECK_EQ(rays.candidates(a.xmax + 1.0, a.ymin, &first), int(a.walls.size()));
  CHECK_EQ(rays.candidates(a.xmin - 1e-9, a.ymin, &first), int(a.walls.size()));
  // inside, the square near the middle of the maze sees some walls, not all
  const int inside = rays.candidates(0.5 * (a.xmin + a.xmax), 0.5 * (a.ymin + a.ymax), &first);
  CHECK(inside > 0 && inside < int(a.walls.size()));
}

// an arena moved by (dx, dy): its bounds, walls and start
static Arena moved(const Arena& a, double dx, double dy) {
  Arena b = a;
  b.xmin += dx, b.xmax += dx, b.ymin += dy, b.ymax += dy;
  b.start.x += dx, b.start.y += dy;
  for (Segment& w : b.walls) w = Segment{w.x1 + dx, w.y1 + dy, w.x2 + dx, w.y2 + dy};
  return b;
}

TEST_CASE("away from the origin each square lists the walls whose box grown by the reach overlaps it, no other") {
  // the documented grid: squares of max(2 cm, the longer side / 256) from (xmin, ymin); a wall goes to every
  // square its bounding box, grown by the reach and 1 mm of slack, overlaps
  const std::pair<double, double> shifts[] = {{3.7, -2.2}, {-5.3, 4.1}, {11.0, 0.0}, {0.0, -7.5}};
  for (const char* name : {"easy", "maze"}) {
    const Arena shipped = load_arena(std::string(EVITE_ARENAS_DIR) + "/" + name + ".arena");
    for (const auto& [dx, dy] : shifts) {
      const Arena a = moved(shipped, dx, dy);
      const WallRays rays(a, kScale, kReach);
      const double cell = std::max(0.02, std::max(a.xmax - a.xmin, a.ymax - a.ymin) / 256);
      const int nx = std::max(1, int(std::ceil((a.xmax - a.xmin) / cell)));
      const int ny = std::max(1, int(std::ceil((a.ymax - a.ymin) / cell)));
      const double r = kReach + 1e-3;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const double x = a.xmin + (i + 0.5) * cell, y = a.ymin + (j + 0.5) * cell;
          std::vector<int> want;
          for (size_t w = 0; w < a.walls.size(); ++w) {
            const Segment& s = a.walls[w];
            const int i0 = std::max(0, int(std::floor((std::min(s.x1, s.x2) - r - a.xmin) / cell)));
            const int i1 = std::min(nx - 1, int(std::floor((std::max(s.x1, s.x2) + r - a.xmin) / cell)));
            const int j0 = std::max(0, int(std::floor((std::min(s.y1, s.y2) - r - a.ymin) / cell)));
            const int j1 = std::min(ny - 1, int(std::floor((std::max(s.y1, s.y2) + r - a.ymin) / cell)));
            if (i0 <= i && i <= i1 && j0 <= j && j <= j1) want.push_back(int(w));
            // whatever the rule, a wall within the reach of the square's centre is listed
            if (distance_to_segment(s, x, y) <= kReach) CHECK(i0 <= i && i <= i1 && j0 <= j && j <= j1);
          }
          const int* first = nullptr;
          const int n = rays.candidates(x, y, &first);
          const std::vector<int> got(first, first + n);
          if (got != want) {
            std::printf("  %s moved by (%g, %g): square (%d, %d) lists %d walls, the rule %zu\n", name, dx, dy, i, j, n,
                        want.size());
            CHECK(got == want);
            return;
          }
        }
      // and in the moved arena the rays are still Box2D's
      const Box2DWalls box2d(a);
      WorldRng rng(13);
      for (int k = 0; k < 5000; ++k) {
        const double cx = a.xmin + (a.xmax - a.xmin) * rng.uniform(), cy = a.ymin + (a.ymax - a.ymin) * rng.uniform();
        Ray ray = ray_from(cx, cy, 2 * M_PI * rng.uniform());
        const float expect = box2d.cast(ray);
        rays.cast(cx, cy, &ray);
        if (!same_bits(ray.max_fraction, expect)) {
          CHECK(same_bits(ray.max_fraction, expect));
          return;
        }
      }
    }
  }
}

TEST_CASE("a ray that starts on a wall, one tangent to a disk and one that starts on a disk: Box2D's fractions") {
  // exact in float: small integers and powers of two, so that t = 0, sigma = 0 and a = 0 hold to the last bit
  Arena a;
  a.xmin = a.ymin = 0;
  a.xmax = a.ymax = 1;
  a.walls = {{0.5, 0.0, 0.5, 1.0}};
  const double scale = 1.0;  // Box2D units of one metre: the vertices as written
  const WallRays rays(a, scale, kReach);
  Ray on{0.5f, 0.25f, 0.75f, 0.25f};  // from a point of the wall x = 0.5 outwards: t = 0
  b2EdgeShape edge;
  edge.SetTwoSided(b2Vec2(0.5f, 0.0f), b2Vec2(0.5f, 1.0f));
  b2RayCastInput in;
  in.p1.Set(on.p1x, on.p1y);
  in.p2.Set(on.p2x, on.p2y);
  in.maxFraction = 1.0f;
  b2RayCastOutput out;
  b2Transform id;
  id.SetIdentity();
  CHECK(edge.RayCast(&out, in, id, 0) && out.fraction == 0.0f);
  rays.cast(0.5, 0.25, &on);
  CHECK(on.max_fraction == 0.0f);
  // disks: tangent (sigma = 0, the hit at 0.5) and from its rim inwards (a = 0)
  b2CircleShape disk;
  disk.m_radius = 1.0f;
  const Ray cases[] = {{-4.0f, 1.0f, 4.0f, 1.0f}, {-1.0f, 0.0f, 1.0f, 0.0f}};
  const float want[] = {0.5f, 0.0f};
  for (int k = 0; k < 2; ++k) {
    Ray ray = cases[k];
    in.p1.Set(ray.p1x, ray.p1y);
    in.p2.Set(ray.p2x, ray.p2y);
    CHECK(disk.RayCast(&out, in, id, 0) && out.fraction == want[k]);
    cast_circle(0.0f, 0.0f, 1.0f, &ray);
    CHECK(ray.max_fraction == want[k]);
  }
}

TEST_CASE("robots outside the arena and on both sides of its origin: the grid gives the readings of every robot") {
  // the field's walls moved to [-1, 1]^2, its bounds to [-1, 1.5]^2, and 42 robots in rows 0.1 m apart, each facing
  // along its row so that its front and back rays meet its neighbours: across x = 0 and y = 0 inside, and from the
  // right and the top walls out past the bounds, where the grid's squares end and a robot sits in the edge square
  Arena a = moved(load_arena(std::string(EVITE_ARENAS_DIR) + "/field.arena"), -1.0, -1.0);
  a.xmax += 0.5, a.ymax += 0.5;
  std::vector<Pose> poses;
  for (int k = 0; k < 6; ++k) poses.push_back(Pose{-0.25 + 0.1 * k, 0.3, 0.0});          // across x = 0
  for (int k = 0; k < 6; ++k) poses.push_back(Pose{0.3, -0.25 + 0.1 * k, M_PI / 2});     // across y = 0
  for (int k = 0; k < 15; ++k) poses.push_back(Pose{1.05 + 0.1 * k, 0.2, 0.0});          // from the right wall out
  for (int k = 0; k < 15; ++k) poses.push_back(Pose{0.2, 1.05 + 0.1 * k, M_PI / 2});     // from the top wall out
  World grid(a, WorldDef{}), every(a, WorldDef{});
  every.use_robot_grid(false);
  for (const Pose& p : poses) {
    grid.add_robot(p);
    every.add_robot(p);
  }
  int wrong = 0, met = 0;
  for (int r = 0; r < grid.num_robots(); ++r) {
    const std::array<double, epuck::kNumIR> d1 = grid.ray_distances(r), d2 = every.ray_distances(r);
    wrong += std::memcmp(d1.data(), d2.data(), sizeof(double) * epuck::kNumIR) != 0;
    met += d2[0] < epuck::kIRRange;  // the front-right ray, at 17 degrees, meets the robot ahead
  }
  std::printf("  %d of %d robots see the robot ahead\n", met, grid.num_robots());
  CHECK_EQ(wrong, 0);
  CHECK(met >= 36);
}

TEST_MAIN()
