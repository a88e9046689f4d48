#include "sim/rays.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace evite::sim {

namespace {
// the grid's square side, metres: a ray's reach (0.107 m for an e-puck) spans a few of them
constexpr double kCell = 0.02;
// at most this many squares along a side: a larger arena gets larger squares
constexpr double kMaxSquares = 256;
// slack on every reach and box test, metres: far above float rounding at Box2D's scale, far below a wall's length
constexpr double kSlack = 1e-3;
}  // namespace

WallRays::WallRays(const Arena& arena, double scale, double reach) {
  for (const Segment& s : arena.walls) {
    // as b2EdgeShape::SetTwoSided stores the vertices, and RayCast derives the rest from them
    const float v1x = float(s.x1 * scale), v1y = float(s.y1 * scale);
    const float v2x = float(s.x2 * scale), v2y = float(s.y2 * scale);
    Edge e{};
    e.v1x = v1x;
    e.v1y = v1y;
    e.rx = v2x - v1x;
    e.ry = v2y - v1y;
    e.nx = e.ry;
    e.ny = -e.rx;
    const float length = std::sqrt(e.nx * e.nx + e.ny * e.ny);  // b2Vec2::Normalize
    if (!(length < FLT_EPSILON)) {
      const float inv = 1.0f / length;
      e.nx *= inv;
      e.ny *= inv;
    }
    e.rr = e.rx * e.rx + e.ry * e.ry;
    const float slack = float(kSlack * scale);
    e.lox = std::min(v1x, v2x) - slack;
    e.hix = std::max(v1x, v2x) + slack;
    e.loy = std::min(v1y, v2y) - slack;
    e.hiy = std::max(v1y, v2y) + slack;
    walls_.push_back(e);
    all_.push_back(int(all_.size()));
  }
  x0_ = arena.xmin;
  y0_ = arena.ymin;
  // 2 cm squares, or coarser in an arena wider than kMaxSquares of them
  cell_ = std::max(kCell, std::max(arena.xmax - arena.xmin, arena.ymax - arena.ymin) / kMaxSquares);
  nx_ = std::max(1, int(std::ceil((arena.xmax - arena.xmin) / cell_)));
  ny_ = std::max(1, int(std::ceil((arena.ymax - arena.ymin) / cell_)));
  // each wall goes to the squares its box, grown by the reach, overlaps: counted, then placed (walls in order)
  const double r = reach + kSlack;
  auto squares = [&](const Segment& s, int* i0, int* i1, int* j0, int* j1) {
    *i0 = std::max(0, int(std::floor((std::min(s.x1, s.x2) - r - x0_) / cell_)));
    *i1 = std::min(nx_ - 1, int(std::floor((std::max(s.x1, s.x2) + r - x0_) / cell_)));
    *j0 = std::max(0, int(std::floor((std::min(s.y1, s.y2) - r - y0_) / cell_)));
    *j1 = std::min(ny_ - 1, int(std::floor((std::max(s.y1, s.y2) + r - y0_) / cell_)));
  };
  first_.assign(size_t(nx_) * ny_ + 1, 0);
  for (const Segment& s : arena.walls) {
    int i0, i1, j0, j1;
    squares(s, &i0, &i1, &j0, &j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++first_[size_t(j) * nx_ + i + 1];
  }
  for (size_t k = 1; k < first_.size(); ++k) first_[k] += first_[k - 1];
  index_.assign(size_t(first_.back()), 0);
  std::vector<int> next(first_.begin(), first_.end() - 1);
  for (size_t w = 0; w < arena.walls.size(); ++w) {
    int i0, i1, j0, j1;
    squares(arena.walls[w], &i0, &i1, &j0, &j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) index_[size_t(next[size_t(j) * nx_ + i]++)] = int(w);
  }
}

int WallRays::candidates(double x, double y, const int** first) const {
  const double fi = std::floor((x - x0_) / cell_), fj = std::floor((y - y0_) / cell_);
  if (!(fi >= 0 && fi < nx_ && fj >= 0 && fj < ny_)) {
    *first = all_.data();
    return int(all_.size());
  }
  const size_t k = size_t(fj) * nx_ + size_t(fi);
  *first = index_.data() + first_[k];
  return first_[k + 1] - first_[k];
}

void WallRays::cast_edges(const int* walls, int n, Ray* ray) const {
  // b2EdgeShape::RayCast in the frame of the walls' body, which is the world's (identity transform)
  const float p1x = ray->p1x, p1y = ray->p1y;
  const float dx = ray->p2x - p1x, dy = ray->p2y - p1y;
  const float lox = std::min(p1x, ray->p2x), hix = std::max(p1x, ray->p2x);
  const float loy = std::min(p1y, ray->p2y), hiy = std::max(p1y, ray->p2y);
  for (int k = 0; k < n; ++k) {
    const Edge& e = walls_[size_t(walls[k])];
    // a hit Box2D accepts lies on both the ray and the edge to within float rounding (1e-5 units), far inside
    // the slack: so an edge whose grown box misses the ray's box is one Box2D would not report
    if (e.lox > hix || e.hix < lox || e.loy > hiy || e.hiy < loy) continue;
    const float numerator = e.nx * (e.v1x - p1x) + e.ny * (e.v1y - p1y);
    const float denominator = e.nx * dx + e.ny * dy;
    if (denominator == 0.0f) continue;
    const float t = numerator / denominator;
    if (t < 0.0f || ray->max_fraction < t) continue;
    const float qx = p1x + t * dx, qy = p1y + t * dy;
    if (e.rr == 0.0f) continue;
    const float s = ((qx - e.v1x) * e.rx + (qy - e.v1y) * e.ry) / e.rr;
    if (s < 0.0f || 1.0f < s) continue;
    if (t < ray->max_fraction) ray->max_fraction = t;
  }
}

void WallRays::cast(double x, double y, Ray* ray) const { cast(x, y, ray, 1); }

void WallRays::cast(double x, double y, Ray* rays, int n) const {
  const int* walls = nullptr;
  const int m = candidates(x, y, &walls);
  for (int k = 0; k < n; ++k) cast_edges(walls, m, rays + k);
}

void cast_circle(float cx, float cy, float radius, Ray* ray) {
  // b2CircleShape::RayCast with the disk at the body's origin
  const float sx = ray->p1x - cx, sy = ray->p1y - cy;
  const float b = (sx * sx + sy * sy) - radius * radius;
  const float rx = ray->p2x - ray->p1x, ry = ray->p2y - ray->p1y;
  const float c = sx * rx + sy * ry;
  const float rr = rx * rx + ry * ry;
  const float sigma = c * c - rr * b;
  if (sigma < 0.0f || rr < FLT_EPSILON) return;
  float a = -(c + std::sqrt(sigma));
  if (0.0f <= a && a <= ray->max_fraction * rr) {
    a /= rr;
    if (a < ray->max_fraction) ray->max_fraction = a;
  }
}

}  // namespace evite::sim
