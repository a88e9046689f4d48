// ε-clustering (the paper's ref [4]; SPEC §4): a vector farther than ε from
// every centre so far founds a new cluster and is its centre for good; any
// other vector belongs to its nearest centre. Centres are kept in creation
// order, so the same vectors in the same order give the same clusters.
//
// assign() looks only at the centres that lie within ε of x along one axis:
// it keeps the centres sorted along every axis and, for each query, scans the
// axis whose window [x_k - ε, x_k + ε] holds the fewest. A centre within ε of
// x lies in every such window, so the labels are those of a full scan (a test
// checks it against one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace evite::sim {

/// An incremental ε-clustering of `dim`-dimensional vectors, Euclidean distance.
class EpsilonClusters {
 public:
  /// dim >= 1, epsilon > 0 (in the vectors' units); throws std::invalid_argument otherwise.
  EpsilonClusters(int dim, double epsilon);

  int dim() const { return dim_; }
  double epsilon() const { return epsilon_; }
  /// number of clusters so far
  int size() const { return int(centres_.size() / std::size_t(dim_)); }
  /// size() × dim centres, row-major, in creation order
  const std::vector<float>& centres() const { return centres_; }

  /// The cluster of x: its nearest centre when that is within ε (ties: the
  /// oldest), otherwise a new cluster centred on x. `hint` (a previous label,
  /// or -1) only makes it faster: a centre closer than ε/2 is the nearest,
  /// since centres lie more than ε apart.
  int assign(const float* x, int hint = -1);

  /// The nearest centre of x without adding one (-1 when there is none), by a
  /// full scan (ties: the oldest);
  /// writes its squared distance to *dist2 if given.
  int nearest(const float* x, float* dist2 = nullptr) const;

  /// Appends a centre (to restore saved clusters); throws std::invalid_argument
  /// when it lies within ε of an existing centre or is not finite.
  void add_centre(const float* x);

 private:
  float dist2(const float* x, int c) const;
  void index_centre(int c);


  int dim_;
  double epsilon_;
  float eps2_;       // ε², the joining radius squared
  float half_eps2_;  // (ε/2)², the radius within which a centre is surely the nearest
  std::vector<float> centres_;
  // per axis, the centres sorted by their coordinate on it (value, then id)
  struct Entry {
    float value;
    int32_t id;
  };
  std::vector<std::vector<Entry>> axes_;
};

}  // namespace evite::sim
