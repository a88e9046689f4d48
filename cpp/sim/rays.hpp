// The IR rays' geometry without Box2D's broadphase: the arena's walls in a
// grid built once per arena, and ray casts that compute, operation for
// operation in float, what Box2D 2.4.1's b2EdgeShape::RayCast and
// b2CircleShape::RayCast compute, so that a ray's distance is the same to the
// last bit (docs/simulator.md, "Rays").
#pragma once

#include <cstdint>
#include <vector>

#include "sim/arena.hpp"

namespace evite::sim {

/// A ray from p1 to p2 in Box2D's units, and the fraction of it already known clear.
struct Ray {
  float p1x, p1y, p2x, p2y;
  float max_fraction = 1.0f;
};

/// The walls of an arena as Box2D's two-sided edges hold them (in Box2D units:
/// `scale` per metre), and for each square of a grid over the arena the walls
/// a ray starting within `reach` metres of a point in that square can meet.
class WallRays {
 public:
  WallRays(const Arena& arena, double scale, double reach);

  /// Shortens `ray` to the nearest wall it meets (max_fraction), as Box2D
  /// would, testing the walls of the square under (x, y) metres, the point the
  /// ray starts within `reach` of; every wall outside the grid.
  void cast(double x, double y, Ray* ray) const;
  /// The same for several rays from within `reach` of one point.
  void cast(double x, double y, Ray* rays, int n) const;

  /// walls a ray from within reach of (x, y) can meet (every wall outside the grid)
  int candidates(double x, double y, const int** first) const;
  int num_walls() const { return int(walls_.size()); }

 private:
  struct Edge {
    float v1x, v1y;  // m_vertex1
    float rx, ry;    // m_vertex2 - m_vertex1
    float nx, ny;    // the normal (r.y, -r.x), normalised as b2Vec2::Normalize does
    float rr;        // dot(r, r)
    float lox, loy, hix, hiy;  // the edge's box grown by kSlack: a ray whose box misses it cannot meet the edge
  };
  void cast_edges(const int* walls, int n, Ray* ray) const;

  std::vector<Edge> walls_;
  std::vector<int> all_;    // 0 .. walls - 1
  double x0_, y0_, cell_;   // the grid's corner and its square's side, metres
  int nx_, ny_;             // squares along x and y
  std::vector<int> first_;  // walls of square k: index_[first_[k] .. first_[k + 1])
  std::vector<int> index_;
};

/// Box2D's b2CircleShape::RayCast of a disk of `radius` centred at (cx, cy),
/// Box2D units, on `ray`: shortens it when the ray meets the disk first.
void cast_circle(float cx, float cy, float radius, Ray* ray);

}  // namespace evite::sim
