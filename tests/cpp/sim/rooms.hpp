// Arenas the simulator's tests share.
#pragma once

#include "sim/arena.hpp"

namespace evite_test {

/// A 4 m x 4 m walled room around the origin, far larger than any test's path, the start pose at the origin.
inline evite::sim::Arena open_room() {
  evite::sim::Arena a;
  a.name = "open";
  a.xmin = -2, a.ymin = -2, a.xmax = 2, a.ymax = 2;
  a.walls = {{-2, -2, 2, -2}, {2, -2, 2, 2}, {2, 2, -2, 2}, {-2, 2, -2, -2}};
  a.start = evite::sim::Pose{0, 0, 0};
  return a;
}

}  // namespace evite_test
