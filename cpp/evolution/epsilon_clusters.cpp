#include "evolution/epsilon_clusters.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <stdexcept>
#include <string>

namespace evite::evolution {

GrowingEpsilonClusters::GrowingEpsilonClusters(int dim, double epsilon) : dim_(dim), epsilon_(epsilon) {
  if (dim < 1) throw std::invalid_argument("EpsilonClusters: dim must be >= 1, got " + std::to_string(dim));
  if (!(epsilon > 0) || !std::isfinite(epsilon))
    throw std::invalid_argument("EpsilonClusters: epsilon must be > 0, got " + std::to_string(epsilon));
  eps2_ = float(epsilon * epsilon);
  half_eps2_ = float(0.25 * epsilon * epsilon * (1.0 - 1e-4));  // a hair less, against rounding
}

namespace {
constexpr int kLeafSize = 64;         // centres per k-d leaf
constexpr int kRebuildAfter = 64;    // centres added outside the tree before it is rebuilt
constexpr int kLanes = 8;            // centres per block of a leaf's lanes

typedef float F8 __attribute__((vector_size(32)));
typedef int32_t I8 __attribute__((vector_size(32)));

// the squared distances from x to the centres of `blocks` blocks of lanes, block b's into d[8b, 8b + 8): lane by lane,
// dimension 0 first, d = d + u * u as the scalar loop does (no contraction: neither SSE2 nor AVX2 fuses)
// (kAvx2 only keeps the AVX2 and the SSE2 copies apart, each inlined into its own target's function)
template <bool kAvx2>
inline void block_distances(const float* x, const float* lanes, int dim, int blocks, float* d) {
  for (int b = 0; b < blocks; ++b) {
    const float* m = lanes + size_t(b) * size_t(dim) * kLanes;
    F8 acc = {};
    for (int k = 0; k < dim; ++k) {
      F8 c;
      __builtin_memcpy(&c, m + size_t(k) * kLanes, sizeof c);
      const F8 u = x[k] - c;
      acc = acc + u * u;
    }
    __builtin_memcpy(d + size_t(b) * kLanes, &acc, sizeof acc);
  }
}

void distances_sse2(const float* x, const float* lanes, int dim, int blocks, float* d) {
  block_distances<false>(x, lanes, dim, blocks, d);
}

__attribute__((target("avx2"))) void distances_avx2(const float* x, const float* lanes, int dim, int blocks, float* d) {
  block_distances<true>(x, lanes, dim, blocks, d);
}

// the squared distance from an 8-d x to a box (lo, hi): per dimension max(lo - x, 0) + max(x - hi, 0), which is
// the scalar code's lo - x, x - hi or 0 exactly, squared, then summed dimension 0 first: its value to the bit
template <bool kAvx2>
inline float box_gap8(const float* x, const float* lo, const float* hi) {
  F8 vx, vl, vh;
  __builtin_memcpy(&vx, x, sizeof vx);
  __builtin_memcpy(&vl, lo, sizeof vl);
  __builtin_memcpy(&vh, hi, sizeof vh);
  const F8 zero = {};
  F8 below = vl - vx, above = vx - vh;
  below = below > zero ? below : zero;
  above = above > zero ? above : zero;
  const F8 t = below + above;
  const F8 q = t * t;
  float gap = q[0];
  for (int k = 1; k < kLanes; ++k) gap += q[k];
  return gap;
}

// whether one of eight distances is within ε
inline bool any_within(const float* d, float eps2) {
  F8 v;
  __builtin_memcpy(&v, d, sizeof v);
  const I8 within = v <= eps2;
  int32_t any = 0;
  for (int l = 0; l < kLanes; ++l) any |= within[l];
  return any != 0;
}

float box_gap8_sse2(const float* x, const float* lo, const float* hi) { return box_gap8<false>(x, lo, hi); }

__attribute__((target("avx2"))) float box_gap8_avx2(const float* x, const float* lo, const float* hi) {
  return box_gap8<true>(x, lo, hi);
}

std::atomic<bool> avx2_allowed{true};

bool cpu_has_avx2() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has && avx2_allowed.load(std::memory_order_relaxed);
}
}  // namespace

void GrowingEpsilonClusters::allow_avx2(bool allow) { avx2_allowed.store(allow, std::memory_order_relaxed); }

void GrowingEpsilonClusters::index_centre(int) {
  if (size() - tree_size_ >= kRebuildAfter) rebuild();
}

void GrowingEpsilonClusters::rebuild() {
  tree_size_ = size();
  ids_.resize(size_t(tree_size_));
  for (int c = 0; c < tree_size_; ++c) ids_[size_t(c)] = c;
  nodes_.clear();
  boxes_.clear();
  build(0, tree_size_);
  // every leaf's centres in lanes
  lanes_.clear();
  const size_t d = size_t(dim_);
  for (Node& node : nodes_) {
    if (node.left >= 0) continue;
    node.lanes = int32_t(lanes_.size());
    const int n = node.end - node.begin;
    for (int b = 0; b < (n + kLanes - 1) / kLanes; ++b)
      for (size_t k = 0; k < d; ++k)
        for (int l = 0; l < kLanes; ++l) {
          const int i = b * kLanes + l;
          lanes_.push_back(i < n ? centres_[size_t(ids_[size_t(node.begin + i)]) * d + k]
                                 : std::numeric_limits<float>::infinity());
        }
  }
}

int GrowingEpsilonClusters::build(int begin, int end) {
  // the node's bounding box
  const int n = int(nodes_.size());
  nodes_.push_back(Node{begin, end, -1, -1});
  boxes_.resize(boxes_.size() + 2 * size_t(dim_));
  float* lo = boxes_.data() + size_t(n) * 2 * size_t(dim_);
  float* hi = lo + dim_;
  for (int k = 0; k < dim_; ++k) {
    lo[k] = centres_[size_t(ids_[size_t(begin)]) * size_t(dim_) + size_t(k)];
    hi[k] = lo[k];
  }
  for (int i = begin; i < end; ++i)
    for (int k = 0; k < dim_; ++k) {
      const float v = centres_[size_t(ids_[size_t(i)]) * size_t(dim_) + size_t(k)];
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  if (end - begin <= kLeafSize) return n;

  // split at the median of the widest axis
  int axis = 0;
  for (int k = 1; k < dim_; ++k)
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  const int mid = begin + (end - begin) / 2;
  const float* c = centres_.data();
  const size_t d = size_t(dim_);
  std::nth_element(ids_.begin() + begin, ids_.begin() + mid, ids_.begin() + end, [c, d, axis](int32_t a, int32_t b) {
    const float va = c[size_t(a) * d + size_t(axis)], vb = c[size_t(b) * d + size_t(axis)];
    return va < vb || (va == vb && a < b);
  });
  const int left = build(begin, mid);
  const int right = build(mid, end);
  nodes_[size_t(n)].left = left;
  nodes_[size_t(n)].right = right;
  return n;
}

float GrowingEpsilonClusters::dist2(const float* x, int c) const {
  const float* m = centres_.data() + size_t(c) * size_t(dim_);
  float d = 0.0f;
  for (int k = 0; k < dim_; ++k) {
    const float e = x[k] - m[k];
    d += e * e;
  }
  return d;
}

int GrowingEpsilonClusters::nearest(const float* x, float* out_dist2) const {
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

int GrowingEpsilonClusters::assign(const float* x, int hint) {
  // fast path: within ε/2 of the hinted centre, no other centre can be nearer
  if (hint >= 0 && hint < size() && dist2(x, hint) < half_eps2_) return hint;

  float best_d = 0.0f;
  int best = search_tree(x, &best_d, stack_);
  // the centres added since the last rebuild (all newer than the tree's: a tie keeps the older)
  for (int c = tree_size_; c < size(); ++c) {
    const float d = dist2(x, c);
    if (d <= eps2_ && (best < 0 || d < best_d)) {
      best = c;
      best_d = d;
    }
  }
  if (best >= 0) return best;

  // none within ε: x founds a cluster
  centres_.insert(centres_.end(), x, x + dim_);
  index_centre(size() - 1);
  return size() - 1;
}

float GrowingEpsilonClusters::box_gap(const float* x, int32_t n, float bound) const {
  const float* lo = boxes_.data() + size_t(n) * 2 * size_t(dim_);
  const float* hi = lo + dim_;
  // 8-d (the sensor vectors): every dimension at once, without the early exit (a gap past the bound stays past it)
  if (dim_ == kLanes) return cpu_has_avx2() ? box_gap8_avx2(x, lo, hi) : box_gap8_sse2(x, lo, hi);
  float gap = 0.0f;
  for (int k = 0; k < dim_ && gap <= bound; ++k) {
    const float u = x[k] < lo[k] ? lo[k] - x[k] : (x[k] > hi[k] ? x[k] - hi[k] : 0.0f);
    gap += u * u;
  }
  return gap;
}

int GrowingEpsilonClusters::search_tree(const float* x, float* out_d, std::vector<Visit>& stack) const {
  int best = -1;
  float best_d = 0.0f;
  // skip a node whose box lies farther than ε (a hair more, against rounding), and once a centre within ε is
  // found, one whose box lies farther than it: every centre in a box is at least the box's gap away (each term of
  // the gap is at most the centre's, summed in the same order, so in float too), so it cannot be nearer, nor tie
  const float reach2 = eps2_ * (1.0f + 1e-4f);
  float bound = reach2;
  stack.clear();
  if (!nodes_.empty()) {
    const float g = box_gap(x, 0, bound);
    if (g <= bound) stack.push_back(Visit{0, g});
  }
  while (!stack.empty()) {
    const Visit v = stack.back();
    stack.pop_back();
    if (v.gap > bound) continue;
    const Node& node = nodes_[size_t(v.node)];
    if (node.left >= 0) {
      // the nearer child last, so that it is searched first and its centres tighten the bound
      const float gl = box_gap(x, node.left, bound), gr = box_gap(x, node.right, bound);
      const bool left_first = gl <= gr;
      const Visit near{left_first ? node.left : node.right, left_first ? gl : gr};
      const Visit far{left_first ? node.right : node.left, left_first ? gr : gl};
      if (far.gap <= bound) stack.push_back(far);
      if (near.gap <= bound) stack.push_back(near);
      continue;
    }
    scan_leaf(x, node, &best, &best_d, &bound);
  }
  *out_d = best_d;
  return best;
}

void GrowingEpsilonClusters::scan_leaf(const float* x, const Node& node, int* best, float* best_d, float* bound) const {
  // a leaf: keep a centre within ε nearer (ties: older) than the best so far, in the leaf's order
  const int n = node.end - node.begin;
  const int blocks = (n + kLanes - 1) / kLanes;
  float d[(kLeafSize + kLanes - 1) / kLanes * kLanes];
  if (cpu_has_avx2())
    distances_avx2(x, lanes_.data() + node.lanes, dim_, blocks, d);
  else
    distances_sse2(x, lanes_.data() + node.lanes, dim_, blocks, d);
  for (int b = 0; b < blocks; ++b) {
    if (!any_within(d + b * kLanes, eps2_)) continue;
    for (int l = 0; l < kLanes && b * kLanes + l < n; ++l) {
      const float dl = d[b * kLanes + l];
      const int32_t c = ids_[size_t(node.begin + b * kLanes + l)];
      if (dl <= eps2_ && (*best < 0 || dl < *best_d || (dl == *best_d && c < *best))) {
        *best = c;
        *best_d = dl;
        *bound = std::min(*bound, dl);
      }
    }
  }
}

void GrowingEpsilonClusters::assign_batch(const float* xs, int64_t n, int32_t* labels, int threads) {
  if (n <= 0) return;
  // every existing centre in the tree, then the tree searched in parallel
  if (tree_size_ < size()) rebuild();
  const int n0 = size();
  std::vector<float> d0(static_cast<size_t>(n));
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  threads = int(std::min<int64_t>(threads, (n + 1023) / 1024));
  const auto search = [&](int64_t begin, int64_t end) {
    std::vector<Visit> stack;
    for (int64_t i = begin; i < end; ++i)
      labels[i] = n0 ? search_tree(xs + size_t(i) * size_t(dim_), &d0[size_t(i)], stack) : -1;
  };
  if (threads <= 1) {
    search(0, n);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(search, n * t / threads, n * (t + 1) / threads);
    for (auto& th : pool) th.join();
  }

  // in order: a centre founded during the call wins only when strictly nearer (ties: the older). The founded
  // centres are kept in lanes too, eight distances at a time, each the scalar sum to the bit
  const size_t block = size_t(dim_) * kLanes;
  std::vector<float> fresh;  // the centres founded during the call, in blocks of lanes (+inf past the last)
  std::vector<float> d;
  const bool avx2 = cpu_has_avx2();
  for (int64_t i = 0; i < n; ++i) {
    const float* x = xs + size_t(i) * size_t(dim_);
    int best = labels[i];
    float best_d = d0[size_t(i)];
    const int founded = size() - n0, blocks = (founded + kLanes - 1) / kLanes;
    d.resize(size_t(blocks) * kLanes);
    if (avx2)
      distances_avx2(x, fresh.data(), dim_, blocks, d.data());
    else
      distances_sse2(x, fresh.data(), dim_, blocks, d.data());
    for (int b = 0; b < blocks; ++b) {
      const float* db = d.data() + size_t(b) * kLanes;
      if (!any_within(db, eps2_)) continue;
      for (int l = 0; l < kLanes && b * kLanes + l < founded; ++l)
        if (db[l] <= eps2_ && (best < 0 || db[l] < best_d)) {
          best = n0 + b * kLanes + l;
          best_d = db[l];
        }
    }
    if (best < 0) {
      centres_.insert(centres_.end(), x, x + dim_);
      best = size() - 1;
      const int lane = founded % kLanes;
      if (lane == 0) fresh.resize(fresh.size() + block, std::numeric_limits<float>::infinity());
      float* m = fresh.data() + fresh.size() - block;
      for (int k = 0; k < dim_; ++k) m[size_t(k) * kLanes + size_t(lane)] = x[k];
    }
    labels[i] = best;
  }
  if (size() - tree_size_ >= kRebuildAfter) rebuild();
}

void GrowingEpsilonClusters::add_centre(const float* x) {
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

}  // namespace evite::evolution
