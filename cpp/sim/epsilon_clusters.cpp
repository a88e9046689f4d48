#include "sim/epsilon_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace evite::sim {

EpsilonClusters::EpsilonClusters(int dim, double epsilon) : dim_(dim), epsilon_(epsilon) {
  if (dim < 1) throw std::invalid_argument("EpsilonClusters: dim must be >= 1, got " + std::to_string(dim));
  if (!(epsilon > 0) || !std::isfinite(epsilon))
    throw std::invalid_argument("EpsilonClusters: epsilon must be > 0, got " + std::to_string(epsilon));
  eps2_ = float(epsilon * epsilon);
  half_eps2_ = float(0.25 * epsilon * epsilon);
  axes_.resize(size_t(dim));
}

void EpsilonClusters::index_centre(int c) {
  const float* m = centres_.data() + size_t(c) * size_t(dim_);
  for (int k = 0; k < dim_; ++k) {
    auto& axis = axes_[size_t(k)];
    const Entry e{m[k], c};
    const auto at = std::upper_bound(axis.begin(), axis.end(), e, [](const Entry& a, const Entry& b) {
      return a.value < b.value || (a.value == b.value && a.id < b.id);
    });
    axis.insert(at, e);
  }
}

float EpsilonClusters::dist2(const float* x, int c) const {
  const float* m = centres_.data() + size_t(c) * size_t(dim_);
  float d = 0.0f;
  for (int k = 0; k < dim_; ++k) {
    const float e = x[k] - m[k];
    d += e * e;
  }
  return d;
}

int EpsilonClusters::nearest(const float* x, float* out_dist2) const {
  const int n = size();
  int best = -1;
  float best_d = 0.0f;
  for (int c = 0; c < n; ++c) {
    const float d = dist2(x, c);
    if (best < 0 || d < best_d) {
      best = c;
      best_d = d;
    }
  }
  if (out_dist2) *out_dist2 = best_d;
  return best;
}

int EpsilonClusters::assign(const float* x, int hint) {
  // fast path: within ε/2 of the hinted centre, no other centre can be nearer
  if (hint >= 0 && hint < size() && dist2(x, hint) < half_eps2_) return hint;

  // the axis whose ε-window around x holds the fewest centres (a hair more than ε, against rounding)
  const double reach = epsilon_ * (1.0 + 1e-5);
  const auto below = [](const Entry& e, double v) { return double(e.value) < v; };
  const auto above = [](double v, const Entry& e) { return v < double(e.value); };
  const Entry* first = nullptr;
  const Entry* last = nullptr;
  for (int k = 0; k < dim_; ++k) {
    const auto& axis = axes_[size_t(k)];
    const auto lo = std::lower_bound(axis.begin(), axis.end(), double(x[k]) - reach, below);
    const auto hi = std::upper_bound(lo, axis.end(), double(x[k]) + reach, above);
    if (!first || hi - lo < last - first) {
      first = axis.data() + (lo - axis.begin());
      last = axis.data() + (hi - axis.begin());
    }
    if (first == last) break;
  }

  // the nearest centre within ε in that window, ties to the oldest
  int best = -1;
  float best_d = 0.0f;
  for (const Entry* e = first; e != last; ++e) {
    const float* m = centres_.data() + size_t(e->id) * size_t(dim_);
    float d = 0.0f;
    for (int k = 0; k < dim_ && d <= eps2_; ++k) {
      const float u = x[k] - m[k];
      d += u * u;
    }
    if (d <= eps2_ && (best < 0 || d < best_d || (d == best_d && e->id < best))) {
      best = e->id;
      best_d = d;
    }
  }
  if (best >= 0) return best;

  // none within ε: x founds a cluster
  centres_.insert(centres_.end(), x, x + dim_);
  index_centre(size() - 1);
  return size() - 1;
}

void EpsilonClusters::add_centre(const float* x) {
  for (int k = 0; k < dim_; ++k)
    if (!std::isfinite(x[k])) throw std::invalid_argument("EpsilonClusters: centre is not finite");
  float d = 0.0f;
  const int c = nearest(x, &d);
  if (c >= 0 && d <= eps2_)
    throw std::invalid_argument("EpsilonClusters: centre " + std::to_string(size()) + " lies within epsilon of centre " +
                                std::to_string(c));
  centres_.insert(centres_.end(), x, x + dim_);
  index_centre(size() - 1);
}

}  // namespace evite::sim
