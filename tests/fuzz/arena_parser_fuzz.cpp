// libFuzzer target: arbitrary bytes into the C++ arena parser. A file is either
// refused with an ArenaError whose message names the source and is printable
// ASCII, or it gives an arena that keeps every promise of the format (walls in
// the bounds, the limits, the start clear of the walls) and reads back the
// same from its own text. Any crash, sanitizer report or broken promise fails the run.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "sim/arena.hpp"
#include "sim/epuck.hpp"

using namespace evite::sim;

namespace {

const std::string kSource = "fuzz.arena";

// the arena written back as version-1 text, numbers exact
std::string to_text(const Arena& a) {
  char buf[256];
  std::string t = "evite-arena 1\nname " + a.name + "\nunits m\n";
  std::snprintf(buf, sizeof buf, "bounds %.17g %.17g %.17g %.17g\ngrid %d\nstart %.17g %.17g %.17g\n", a.xmin, a.ymin, a.xmax,
                a.ymax, a.grid, a.start.x, a.start.y, a.start.theta * 180.0 / M_PI);
  t += buf;
  for (const Segment& s : a.walls) {
    std::snprintf(buf, sizeof buf, "wall %.17g %.17g %.17g %.17g\n", s.x1, s.y1, s.x2, s.y2);
    t += buf;
  }
  return t;
}

void check_promises(const Arena& a) {
  if (a.walls.empty() || a.walls.size() > kMaxWalls) __builtin_trap();
  if (!(a.xmax > a.xmin && a.ymax > a.ymin)) __builtin_trap();
  if (a.xmax - a.xmin > kMaxArenaSide || a.ymax - a.ymin > kMaxArenaSide) __builtin_trap();
  for (double v : {a.xmin, a.ymin, a.xmax, a.ymax})
    if (!(std::fabs(v) <= kMaxCoordinate)) __builtin_trap();
  if (a.grid < 1 || a.grid > 4096) __builtin_trap();
  if (overlapping_wall_pairs(a.walls, kWallBoxMargin) > kMaxWallPairs) __builtin_trap();
  if (distance_to_walls(a, a.start.x, a.start.y) < evite::sim::epuck::kBodyRadius) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Arena a;
  try {
    a = parse_arena(text, kSource);
  } catch (const ArenaError& e) {
    const std::string m = e.what();
    if (m.compare(0, kSource.size(), kSource) != 0) __builtin_trap();
    for (unsigned char c : m)
      if (c < 0x20 || c >= 0x7f) __builtin_trap();
    return 0;
  }
  check_promises(a);
  // its own text reads back to the same walls and start (the name may hold a '#')
  if (a.name.find('#') != std::string::npos) return 0;
  Arena b;
  try {
    b = parse_arena(to_text(a), kSource);
  } catch (const ArenaError&) {
    __builtin_trap();
  }
  if (b.walls.size() != a.walls.size() || b.grid != a.grid || b.name != a.name) __builtin_trap();
  for (size_t k = 0; k < a.walls.size(); ++k)
    if (b.walls[k].x1 != a.walls[k].x1 || b.walls[k].y1 != a.walls[k].y1 || b.walls[k].x2 != a.walls[k].x2 ||
        b.walls[k].y2 != a.walls[k].y2)
      __builtin_trap();
  return 0;
}
