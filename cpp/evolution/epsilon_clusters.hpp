// ε-clustering (the paper's §3.1 and its ref [4]): a vector farther than ε from
// every centre so far founds a new cluster and is its centre for good; any
// other vector belongs to its nearest centre. Centres are kept in creation
// order, so the same vectors in the same order give the same clusters.
//
// assign() finds the centres within ε of x in a balanced k-d tree of the
// centres (bounding box per node, a subtree skipped when its box lies farther
// than ε), plus a short list of the centres added since the tree was last
// rebuilt. Skipping only what cannot be within ε, it gives the labels of a
// full scan (a test checks it against one). A leaf's distances are computed
// eight centres at a time, each lane summing its dimensions in index order
// with the scalar code's single-precision operations: the same distances to
// the bit, in vector registers (AVX2 when the processor has it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace evite::evolution {

/// An incremental ε-clustering of `dim`-dimensional vectors, Euclidean distance.
/// ctl::FixedEpsilonClusters exists for the robot, which may not allocate: same labels, fixed capacity, no heap.
class GrowingEpsilonClusters {
 public:
  /// dim >= 1, epsilon > 0 (in the vectors' units); throws std::invalid_argument otherwise.
  GrowingEpsilonClusters(int dim, double epsilon);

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

  /// Labels of n vectors (row-major n × dim) exactly as n assign() calls in
  /// row order would give them. The search among the centres that exist
  /// before the call runs on `threads` threads (0: all cores); then one pass
  /// in order weighs the centres founded during the call.
  void assign_batch(const float* xs, int64_t n, int32_t* labels, int threads = 0);

  /// The nearest centre of x without adding one (-1 when there is none), by a
  /// full scan (ties: the oldest);
  /// writes its squared distance to *dist2 if given.
  int nearest(const float* x, float* dist2 = nullptr) const;

  /// Whether the vector kernels may use AVX2 where the processor has it (default true); false runs the SSE2
  /// ones, which every x86-64 has, so that a test compares both. For every instance of the process.
  static void allow_avx2(bool allow);

  /// Appends a centre (to restore saved clusters); throws std::invalid_argument
  /// when it lies within ε of an existing centre or is not finite.
  void add_centre(const float* x);

 private:
  // a node waiting on search_tree's stack, with its box's squared distance from the vector
  struct Visit {
    int32_t node;
    float gap;
  };
  float dist2(const float* x, int c) const;
  void index_centre(int c);
  // the nearest tree centre within ε (or -1), its squared distance in *d
  int search_tree(const float* x, float* d, std::vector<Visit>& stack) const;
  // the squared distance from x to node n's box, summed until it exceeds `bound`
  float box_gap(const float* x, int32_t n, float bound) const;
  void rebuild();
  int build(int begin, int end);


  int dim_;
  double epsilon_;
  float eps2_;       // ε², the joining radius squared
  float half_eps2_;  // (ε/2)², the radius within which a centre is surely the nearest
  std::vector<float> centres_;
  // the k-d tree over centres [0, tree_size_): node boxes are 2 × dim floats
  // (low corner, high corner) in boxes_; a leaf holds ids_[begin, end)
  struct Node {
    int32_t begin = 0, end = 0;
    int32_t left = -1, right = -1;  // children, -1 for a leaf
    int32_t lanes = -1;             // a leaf: where its centres start in lanes_
  };
  // a leaf's centres scanned eight at a time: the centres, in the leaf's order, in blocks of 8 lanes, dimension k
  // of a block's lanes contiguous; lanes past the leaf's end hold +inf and are never within ε
  void scan_leaf(const float* x, const Node& node, int* best, float* best_d, float* bound) const;
  std::vector<Node> nodes_;
  std::vector<float> lanes_;
  std::vector<float> boxes_;
  std::vector<int32_t> ids_;
  int tree_size_ = 0;
  std::vector<Visit> stack_;  // scratch for assign()
};

}  // namespace evite::evolution
