// Arena files: the shipped ones load; each kind of bad file is refused with its file, line and key.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "check.hpp"
#include "sim/arena.hpp"

using namespace evite::sim;

static const std::string kGood =
    "evite-arena 1\nname t\nunits m\nbounds 0 0 1 1\nstart 0.5 0.5 90\nbox 0 0 1 1\n";

TEST_CASE("shipped arenas load with their names") {
  for (const char* n : {"easy", "graph", "maze", "field"}) {
    const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/" + n + ".arena");
    CHECK(a.name == n);
    CHECK(a.walls.size() >= 4);
    CHECK(a.grid == 100);
  }
}

TEST_CASE("a good file parses, box sugar gives four walls, heading in degrees") {
  const Arena a = parse_arena(kGood, "t.arena");
  CHECK(a.walls.size() == 4);
  CHECK_NEAR(a.start.theta, 1.5707963, 1e-6);
  CHECK_NEAR(a.square_side(), 1.0, 1e-12);
}

TEST_CASE("polygon closes itself, polyline does not") {
  const Arena a = parse_arena(kGood + "polygon 0.1 0.1 0.2 0.1 0.2 0.2\npolyline 0.7 0.7 0.8 0.7 0.8 0.8\n", "t.arena");
  CHECK(a.walls.size() == 4 + 3 + 2);
}

TEST_CASE("missing key is refused naming it") {
  CHECK_THROWS_WITH(parse_arena("evite-arena 1\nname t\nunits m\nbounds 0 0 1 1\nbox 0 0 1 1\n", "f.arena"),
                    "f.arena: key 'start': missing key");
  CHECK_THROWS_WITH(parse_arena("evite-arena 1\nname t\nbounds 0 0 1 1\nstart .5 .5 0\nbox 0 0 1 1\n", "f.arena"),
                    "key 'units'");
}

TEST_CASE("wall outside the bounds is refused with its line") {
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.5 0.5 1.5 0.5\n", "f.arena"), "f.arena:7: key 'wall': wall point outside the bounds");
}

TEST_CASE("start inside a wall is refused") {
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.5 0.4 0.5 0.6\n", "f.arena"), "f.arena:5: key 'start': start inside a wall");
}

TEST_CASE("unknown version is refused") {
  CHECK_THROWS_WITH(parse_arena("evite-arena 2\n", "f.arena"), "f.arena:1: key 'evite-arena': unknown format version 2");
  CHECK_THROWS_WITH(parse_arena("name x\n", "f.arena"), "must start with 'evite-arena <version>'");
}

TEST_CASE("non-numeric value is refused naming the token") {
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.1 0.1 abc 0.2\n", "f.arena"), "f.arena:7: key 'wall': 'abc' is not a finite number");
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.1 0.1 nan 0.2\n", "f.arena"), "is not a finite number");
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.1 0.1 0.2\n", "f.arena"), "expected 4 numbers");
}

TEST_CASE("unknown key and unreadable file are refused") {
  CHECK_THROWS_WITH(parse_arena(kGood + "door 1 2\n", "f.arena"), "f.arena:7: key 'door': unknown key");
  CHECK_THROWS_WITH(load_arena("/nonexistent/x.arena"), "/nonexistent/x.arena: cannot read the file");
}

TEST_CASE("a directory is refused as a directory") {
  CHECK_THROWS_WITH(load_arena(EVITE_ARENAS_DIR), std::string(EVITE_ARENAS_DIR) + ": is a directory, not an arena file");
}

TEST_CASE("binary bytes are refused at their offset, and never quoted raw") {
  std::string text = "evite-arena 1\nname t\n";
  text += std::string("\xff\xfe\x00\x01", 4);
  CHECK_THROWS_WITH(parse_arena(text, "f.arena"), "f.arena: not an arena file: byte 0xff at offset 21 is not UTF-8 text");
  // valid UTF-8 in a token is quoted with its bytes escaped, long tokens cut
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.1 0.1 \xc3\xa9 0.2\n", "f.arena"), "'\\xc3\\xa9' is not a finite number");
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.1 0.1 " + std::string(5000, 'x') + " 0.2\n", "f.arena"),
                    "'" + std::string(32, 'x') + "...' is not a finite number");
}

TEST_CASE("absurd bounds are refused with the limit") {
  CHECK_THROWS_WITH(parse_arena("evite-arena 1\nname t\nunits m\nbounds 0 0 1e6 1e6\n", "f.arena"),
                    "f.arena:4: key 'bounds': 1e+06 is beyond the limit: every bound within +-100 m");
  CHECK_THROWS_WITH(parse_arena("evite-arena 1\nname t\nunits m\nbounds -1e300 0 1e300 1\n", "f.arena"),
                    "f.arena:4: key 'bounds': -1e+300 is beyond the limit");
  CHECK_THROWS_WITH(parse_arena("evite-arena 1\nname t\nunits m\nbounds 0 0 50 1\n", "f.arena"),
                    "f.arena:4: key 'bounds': the bounds are 50 m x 1 m; an arena is at most 10 m on a side");
  // a grid or a heading above the coordinate limit is not a coordinate
  const Arena a = parse_arena("evite-arena 1\nname t\nunits m\nbounds 0 0 1 1\ngrid 4096\nstart 0.5 0.5 270\nbox 0 0 1 1\n", "f.arena");
  CHECK(a.grid == 4096);
}

// every pair tested, the independent oracle of the sweep
static long long brute_force_pairs(const std::vector<Segment>& w, double m) {
  long long n = 0;
  for (size_t i = 0; i < w.size(); ++i)
    for (size_t j = i + 1; j < w.size(); ++j) {
      const auto lo = [](double a, double b) { return a < b ? a : b; };
      const auto hi = [](double a, double b) { return a > b ? a : b; };
      const bool x = lo(w[j].x1, w[j].x2) - m <= hi(w[i].x1, w[i].x2) + m && lo(w[i].x1, w[i].x2) - m <= hi(w[j].x1, w[j].x2) + m;
      const bool y = lo(w[j].y1, w[j].y2) - m <= hi(w[i].y1, w[i].y2) + m && lo(w[i].y1, w[i].y2) - m <= hi(w[j].y1, w[j].y2) + m;
      n += x && y;
    }
  return n;
}

TEST_CASE("overlapping wall pairs match a brute-force count") {
  uint64_t state = 7;
  const auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Segment> w;
    for (int k = 0; k < 300; ++k) {
      const double x = uniform(), y = uniform(), len = uniform() * (trial % 2 ? 0.5 : 0.05);
      // a quarter on a coarse lattice, so that boxes touch exactly
      if (k % 4 == 0) w.push_back({std::floor(x * 10) / 10, std::floor(y * 10) / 10, std::floor(x * 10) / 10 + 0.1, std::floor(y * 10) / 10});
      else w.push_back({x, y, x + len * (uniform() - 0.5), y + len * (uniform() - 0.5)});
    }
    for (double m : {0.0, kWallBoxMargin, 0.05}) CHECK(overlapping_wall_pairs(w, m) == brute_force_pairs(w, m));
  }
  CHECK(overlapping_wall_pairs({{0, 0, 1, 0}, {0, 0, 1, 0}, {0, 0, 1, 0}}, 0.0) == 3);
  CHECK(overlapping_wall_pairs({{0, 0, 1, 0}, {0, 1, 1, 1}}, 0.0) == 0);
}

TEST_CASE("walls crossing in too many pairs are refused with the limit") {
  // 7000 identical walls overlap in 7000 * 6999 / 2 = 24,496,500 pairs, the box's four corners in 4 more
  std::string text = kGood;
  for (int k = 0; k < 7000; ++k) text += "wall 0.8 0.1 0.8 0.9\n";
  CHECK_THROWS_WITH(parse_arena(text, "f.arena"), "f.arena: key 'wall': 7004 walls whose boxes overlap in 24496504 pairs; the simulator takes at most 20000000");
  // as many walls side by side, apart, pass
  std::string apart = "evite-arena 1\nname t\nunits m\nbounds 0 0 8 1\nstart 0.5 0.5 90\nbox 0 0 8 1\n";
  char line[64];
  for (int k = 0; k < 7000; ++k) {
    std::snprintf(line, sizeof line, "wall %.4f 0.8 %.4f 0.9\n", 1 + k * 0.001, 1 + k * 0.001);
    apart += line;
  }
  CHECK(parse_arena(apart, "f.arena").walls.size() == 7004);
}

TEST_CASE("distance field equals the distance to the walls below its cap") {
  const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/maze.arena");
  std::vector<double> xs, ys;
  for (double x = 0.001; x < 0.7; x += 0.013) xs.push_back(x);
  for (double y = 0.002; y < 0.7; y += 0.017) ys.push_back(y);
  std::vector<double> d(xs.size() * ys.size());
  const double cap = 0.05;
  distance_field(a, xs.data(), xs.size(), ys.data(), ys.size(), cap, d.data());
  for (size_t j = 0; j < ys.size(); ++j)
    for (size_t i = 0; i < xs.size(); ++i) {
      const double exact = distance_to_walls(a, xs[i], ys[j]);
      CHECK(d[j * xs.size() + i] == (exact < cap ? exact : cap));
    }
}

TEST_MAIN()
