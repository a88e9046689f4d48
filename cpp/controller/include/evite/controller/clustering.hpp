// Nearest-centre lookup and incremental epsilon-clustering.
//
// Distances are squared Euclidean, summed dimension by dimension in index
// order with single-precision operations only, so that the host and the
// Cortex-M4 round identically (the build disables FMA contraction).
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "evite/controller/status.hpp"

namespace evite::ctl {

/// True when every component of v[0..n) is finite (no NaN, no infinity).
inline bool all_finite(const float* v, int n) {
  for (int d = 0; d < n; ++d) {
    const float x = v[d];
    // x - x is NaN for NaN and for +-inf, 0 otherwise
    if (!(x - x == 0.0f)) return false;
  }
  return true;
}

/// Squared Euclidean distance between two Dim-vectors, in input units^2.
template <int Dim>
inline float squared_distance(const float* a, const float* b) {
  float acc = 0.0f;
  for (int d = 0; d < Dim; ++d) {
    const float diff = a[d] - b[d];
    acc = acc + diff * diff;
  }
  return acc;
}

/// Index of the centre nearest to v among the n column-stored centres
/// (column c at centres + c * Dim); ties go to the lowest index.
///
/// `hint` (a likely answer, such as the previous step's, or -1) only makes it
/// faster: its distance bounds the search, and a centre's partial sum stops as
/// soon as it exceeds the best so far. Partial sums of squares never decrease,
/// so the answer is that of a full scan, bit for bit.
template <int Dim>
inline int nearest_centre(const float* centres, int n, const float* v, int hint = -1) {
  EVITE_CTL_ASSERT(n >= 1);
  int best = (hint >= 0 && hint < n) ? hint : 0;
  float best_d = squared_distance<Dim>(centres + best * Dim, v);
  for (int c = 0; c < n; ++c) {
    if (c == best) continue;
    const float* x = centres + c * Dim;
    float acc = 0.0f;
    int d = 0;
    for (; d < Dim; ++d) {
      const float diff = x[d] - v[d];
      acc = acc + diff * diff;
      if (acc > best_d) break;
    }
    if (d < Dim) continue;
    if (acc < best_d || (acc == best_d && c < best)) {
      best_d = acc;
      best = c;
    }
  }
  return best;
}

namespace detail {

/// The lane-by-lane scan of CentreIndex: block b holds dimension d of
/// centres 8b..8b+7 at soa[(b * Dim + d) * 8 + l]. Portable scalar code: the
/// microcontroller's path, and the oracle of the vector kernels below.
template <int Dim>
inline int scan_blocks_scalar(const float* soa, int blocks, const float* v) {
  constexpr int kLanes = 8;
  int best = 0;
  float best_d = std::numeric_limits<float>::infinity();
  for (int b = 0; b < blocks; ++b) {
    float acc[kLanes] = {};
    const float* block = soa + b * Dim * kLanes;
    for (int d = 0; d < Dim; ++d) {
      const float vd = v[d];
      const float* col = block + d * kLanes;
      for (int l = 0; l < kLanes; ++l) {
        const float diff = col[l] - vd;
        acc[l] = acc[l] + diff * diff;
      }
    }
    for (int l = 0; l < kLanes; ++l)
      if (acc[l] < best_d) {
        best_d = acc[l];
        best = b * kLanes + l;
      }
  }
  // a first centre at infinite distance (an infinite input) still answers 0, as a full scan would
  return best;
}

#if defined(__GNUC__) || defined(__clang__)
#define EVITE_CTL_VECTOR_EXT 1

// eight floats / int32 in one GCC / Clang vector (one AVX register, two SSE ones; plain registers where the target
// has no vector unit)
typedef float F8 __attribute__((vector_size(32)));
typedef std::int32_t I8 __attribute__((vector_size(32)));
typedef std::uint16_t U8 __attribute__((vector_size(16)));

// every lane of *m set to the smallest lane of *m (three exchanges: halves, pairs, neighbours; the lanes are never
// NaN where this is used). Vectors go through pointers: one passed or returned by value would change the ABI
// between the SSE2 and AVX2 callers.
template <class V>
__attribute__((always_inline)) inline void all_lanes_min(V* m) {
  V a = *m;
  V b = __builtin_shufflevector(a, a, 4, 5, 6, 7, 0, 1, 2, 3);
  a = b < a ? b : a;
  b = __builtin_shufflevector(a, a, 2, 3, 0, 1, 6, 7, 4, 5);
  a = b < a ? b : a;
  b = __builtin_shufflevector(a, a, 1, 0, 3, 2, 5, 4, 7, 6);
  *m = b < a ? b : a;
}

// the eight lane sums of one block, dimensions in index order, no fused multiply-add (through a pointer, as
// above)
template <int Dim>
__attribute__((always_inline)) inline void block_distances(const float* block, const F8 (&q)[Dim], F8* out) {
  F8 acc = F8{};
  for (int d = 0; d < Dim; ++d) {
    F8 col;
    __builtin_memcpy(&col, block + d * 8, sizeof col);
    const F8 diff = col - q[d];
    acc = acc + diff * diff;
  }
  *out = acc;
}
#endif

#if (defined(__x86_64__) || defined(__i386__)) && defined(EVITE_CTL_VECTOR_EXT)
#define EVITE_CTL_X86_KERNELS 1

// The same lane sums in vector registers (each lane adds its dimensions in
// index order, no fused multiply-add), so every distance is the scalar
// scan's bit for bit. Branchless keeps per lane the first strictly smaller
// distance and its index, then takes the smallest over the lanes, ties to
// the lower index: the scalar scan's answer. Otherwise a block whose lanes
// are all no closer than the best so far is skipped with one test, and the
// others are scanned as the scalar code does.
template <int Dim, bool Branchless>
__attribute__((always_inline)) inline int scan_blocks_vector(const float* soa, int blocks, const float* v) {
  F8 q[Dim];
  for (int d = 0; d < Dim; ++d) q[d] = F8{} + v[d];
  const float inf = std::numeric_limits<float>::infinity();
  if constexpr (Branchless) {
    F8 lane_d = F8{} + inf;
    I8 lane_i = {0, 1, 2, 3, 4, 5, 6, 7};
    I8 index = {0, 1, 2, 3, 4, 5, 6, 7};
    for (int b = 0; b < blocks; ++b) {
      F8 acc;
      block_distances<Dim>(soa + b * Dim * 8, q, &acc);
      const I8 closer = acc < lane_d;
      lane_d = closer ? acc : lane_d;
      lane_i = closer ? index : lane_i;
      index = index + 8;
    }
    // the smallest distance over the lanes, then the lowest index among the lanes that hold it
    F8 m = lane_d;
    all_lanes_min(&m);
    I8 at = lane_d == m ? lane_i : I8{} + 0x7fffffff;
    all_lanes_min(&at);
    // every lane at infinity (an infinite input): lane 0 still holds index 0
    return at[0];
  }
  int best = 0;
  float best_d = inf;
  for (int b = 0; b < blocks; ++b) {
    F8 acc;
    block_distances<Dim>(soa + b * Dim * 8, q, &acc);
    const I8 closer = acc < (F8{} + best_d);
    std::int32_t any = 0;
    for (int l = 0; l < 8; ++l) any |= closer[l];
    if (!any) continue;
    for (int l = 0; l < 8; ++l)
      if (acc[l] < best_d) {
        best_d = acc[l];
        best = b * 8 + l;
      }
  }
  return best;
}

/// The vector scan for any x86-64 (SSE2).
template <int Dim>
inline int scan_blocks_sse2(const float* soa, int blocks, const float* v) {
  return scan_blocks_vector<Dim, false>(soa, blocks, v);
}

/// The vector scan compiled for AVX2; call only where cpu_has_avx2().
template <int Dim>
__attribute__((target("avx2"))) int scan_blocks_avx2(const float* soa, int blocks, const float* v) {
  return scan_blocks_vector<Dim, true>(soa, blocks, v);
}

/// Whether this processor runs AVX2 (asked once).
inline bool cpu_has_avx2() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
}
#endif

/// The lanes of the pruned search (CentreIndex with more than kPlainCentres centres): the centres in a k-d order,
/// so that the eight centres of a block and the 64 of a group of eight blocks lie close together, with the
/// bounding box of each block and of each group. A box's bound sums, dimension by dimension in index order, the
/// square of v's distance to the box's interval in that dimension, with the float operations of a distance: every
/// term is at most the matching term of any member's distance (float subtraction and squaring are monotonic), and
/// so is every partial sum, so the bound never exceeds a member's computed distance. The search skips a box whose
/// bound exceeds the best distance so far: nothing in it can be nearer, nor tie. Ties go to the lowest centre index
/// whatever the order of the scan, so the answer is the full scan's, bit for bit.
template <int MaxN, int Dim>
struct PrunedLayout {
  static constexpr int kBlocks = (MaxN + 7) / 8;
  static constexpr int kGroups = (kBlocks + 7) / 8;
  static constexpr int kGroupRows = (kGroups + 7) / 8;
  std::uint16_t lane_centre[kBlocks * 8];  // the centre in each lane (0xFFFF: a padding lane)
  float block_lo[kGroups * Dim * 8];       // block 8g + k's box in dimension d at [(g * Dim + d) * 8 + k]
  float block_hi[kGroups * Dim * 8];
  float group_lo[kGroupRows * Dim * 8];  // group 8h + k's box in dimension d at [(h * Dim + d) * 8 + k]
  float group_hi[kGroupRows * Dim * 8];
};

/// The nearest centre of v in the lanes of blocks [0, blocks), any order, by a full scan: the smallest distance, ties
/// to the lowest centre index; 0 when no distance is below infinity. Portable code, for targets without GCC / Clang
/// vector types.
template <int Dim>
inline int scan_lanes_scalar(const float* soa, const std::uint16_t* lane_centre, int blocks, const float* v) {
  int best = 0;
  float best_d = std::numeric_limits<float>::infinity();
  for (int b = 0; b < blocks; ++b)
    for (int l = 0; l < 8; ++l) {
      float acc = 0.0f;
      for (int d = 0; d < Dim; ++d) {
        const float diff = soa[(b * Dim + d) * 8 + l] - v[d];
        acc = acc + diff * diff;
      }
      const int c = lane_centre[b * 8 + l];
      if (acc < best_d || (acc == best_d && c < best)) {
        best_d = acc;
        best = c;
      }
    }
  return best;
}

#ifdef EVITE_CTL_VECTOR_EXT
// the bounds of eight boxes (box k's interval in dimension d at lo[d * 8 + k], hi[d * 8 + k])
template <int Dim>
__attribute__((always_inline)) inline void box_bounds(const float* lo, const float* hi, const F8 (&q)[Dim], F8* out) {
  F8 acc = F8{};
  for (int d = 0; d < Dim; ++d) {
    F8 l, h;
    __builtin_memcpy(&l, lo + d * 8, sizeof l);
    __builtin_memcpy(&h, hi + d * 8, sizeof h);
    const F8 below = l - q[d], above = q[d] - h;  // at most one is positive (lo <= hi)
    F8 t = below > above ? below : above;
    t = t > F8{} ? t : F8{};
    acc = acc + t * t;
  }
  *out = acc;
}

// one block's eight distances against the best so far: the smallest, ties to the lowest centre index
template <int Dim>
__attribute__((always_inline)) inline void scan_lanes_block(const float* block, const std::uint16_t* lane_centre,
                                                            const F8 (&q)[Dim], float* best_d, int* best) {
  F8 acc;
  block_distances<Dim>(block, q, &acc);
  F8 m = acc;
  all_lanes_min(&m);
  U8 c16;
  __builtin_memcpy(&c16, lane_centre, sizeof c16);
  I8 at = acc == m ? __builtin_convertvector(c16, I8) : I8{} + 0x7fffffff;
  all_lanes_min(&at);
  if (m[0] < *best_d || (m[0] == *best_d && at[0] < *best)) {
    *best_d = m[0];
    *best = at[0];
  }
}

// the blocks of group g whose bound does not exceed the best so far; `first` (a group's first visit) scans the
// block of the lowest bound before the others
template <int Dim>
__attribute__((always_inline)) inline void scan_group(int g, int blocks, const float* soa,
                                                      const std::uint16_t* lane_centre, const float* block_lo,
                                                      const float* block_hi, const F8 (&q)[Dim], bool first,
                                                      float* best_d, int* best) {
  F8 lb;
  box_bounds<Dim>(block_lo + g * Dim * 8, block_hi + g * Dim * 8, q, &lb);
  const int b0 = g * 8, count = blocks - b0 < 8 ? blocks - b0 : 8;
  int done = -1;
  if (first) {
    done = 0;
    for (int k = 1; k < count; ++k)
      if (lb[k] < lb[done]) done = k;
    scan_lanes_block<Dim>(soa + (b0 + done) * Dim * 8, lane_centre + (b0 + done) * 8, q, best_d, best);
  }
  for (int k = 0; k < count; ++k)
    if (k != done && lb[k] <= *best_d)
      scan_lanes_block<Dim>(soa + (b0 + k) * Dim * 8, lane_centre + (b0 + k) * 8, q, best_d, best);
}

// the pruned search over blocks [0, blocks) of a PrunedLayout: the group of the lowest bound first, then every group
// whose bound does not exceed the best so far (finite v)
template <int MaxN, int Dim>
__attribute__((always_inline)) inline int scan_pruned_vector(const float* soa, const PrunedLayout<MaxN, Dim>& t,
                                                             int blocks, const float* v) {
  F8 q[Dim];
  for (int d = 0; d < Dim; ++d) q[d] = F8{} + v[d];
  const int groups = (blocks + 7) / 8;
  float group_bound[PrunedLayout<MaxN, Dim>::kGroupRows * 8];
  for (int h = 0; h * 8 < groups; ++h) {
    F8 lb;
    box_bounds<Dim>(t.group_lo + h * Dim * 8, t.group_hi + h * Dim * 8, q, &lb);
    __builtin_memcpy(group_bound + h * 8, &lb, sizeof lb);
  }
  int g0 = 0;
  for (int g = 1; g < groups; ++g)
    if (group_bound[g] < group_bound[g0]) g0 = g;
  float best_d = std::numeric_limits<float>::infinity();
  int best = 0;
  scan_group<Dim>(g0, blocks, soa, t.lane_centre, t.block_lo, t.block_hi, q, true, &best_d, &best);
  for (int g = 0; g < groups; ++g)
    if (g != g0 && group_bound[g] <= best_d)
      scan_group<Dim>(g, blocks, soa, t.lane_centre, t.block_lo, t.block_hi, q, false, &best_d, &best);
  return best;
}

/// The pruned search for any GCC / Clang target (SSE2 on x86-64).
template <int MaxN, int Dim>
inline int scan_pruned(const float* soa, const PrunedLayout<MaxN, Dim>& t, int blocks, const float* v) {
  return scan_pruned_vector<MaxN, Dim>(soa, t, blocks, v);
}

#ifdef EVITE_CTL_X86_KERNELS
/// The pruned search compiled for AVX2; call only where cpu_has_avx2().
template <int MaxN, int Dim>
__attribute__((target("avx2"))) int scan_pruned_avx2(const float* soa, const PrunedLayout<MaxN, Dim>& t, int blocks,
                                                     const float* v) {
  return scan_pruned_vector<MaxN, Dim>(soa, t, blocks, v);
}
#endif
#endif

/// CentreIndex scans every block up to this many centres, and prunes above.
inline constexpr int kPlainCentres = 192;

/// Storage for the pruned search (empty below it, so that the small builds' index keeps its size).
template <int MaxN, int Dim, bool Pruned>
struct PrunedStore {};
template <int MaxN, int Dim>
struct PrunedStore<MaxN, Dim, true> {
  PrunedLayout<MaxN, Dim> layout_;
};

}  // namespace detail

/// A structure-of-arrays copy of up to MaxN centres for nearest-centre search:
/// dimension d of centres 8k..8k+7 lies contiguous, so one pass computes eight
/// distances at once. Each lane sums its dimensions in index order with the
/// same single-precision operations as squared_distance, so the answer is that
/// of nearest_centre, bit for bit, on any target; padding lanes hold +inf and
/// are never chosen. On x86 the scan runs in vector registers (AVX2 when the
/// processor has it, chosen at run time); elsewhere it is portable scalar code.
///
/// Above kPlainUpTo centres of capacity (the host build, never a robot's) and in use, the lanes follow a k-d
/// order instead, with each block's and each group's bounding box (detail::PrunedLayout), and the search skips the
/// boxes that cannot hold the answer: the same answer, scanning a few blocks of several hundred.
template <int MaxN, int Dim>
class CentreIndex : private detail::PrunedStore<MaxN, Dim, (MaxN > detail::kPlainCentres)> {
  static_assert(MaxN >= 1 && Dim >= 1, "need at least one centre of one dimension");

 public:
  static constexpr int kLanes = 8;
  static constexpr int kBlocks = (MaxN + kLanes - 1) / kLanes;
  /// The centres up to which every block is scanned, in the given order: below it, bounding the boxes costs more
  /// than it saves (on phase-1 readings, about even at 200 centres).
  static constexpr int kPlainUpTo = detail::kPlainCentres;
  /// Whether the capacity exceeds kPlainUpTo: the index then keeps the pruned layout.
  static constexpr bool kPruned = MaxN > kPlainUpTo;

  /// Copies n <= MaxN centres stored centre by centre (centre c at centres + c * Dim; finite).
  void build(const float* centres, int n) {
    EVITE_CTL_ASSERT(n >= 0 && n <= MaxN);
    n_ = n;
    const float inf = std::numeric_limits<float>::infinity();
    if constexpr (kPruned) {
      detail::PrunedLayout<MaxN, Dim>& t = this->layout_;
      for (int k = 0; k < kBlocks * kLanes; ++k) t.lane_centre[k] = k < n ? static_cast<std::uint16_t>(k) : 0xFFFFu;
      if (n > kPlainUpTo) kd_order(centres, 0, n);
      for (int b = 0; b < kBlocks; ++b)
        for (int d = 0; d < Dim; ++d)
          for (int l = 0; l < kLanes; ++l) {
            const int k = b * kLanes + l;
            soa_[(b * Dim + d) * kLanes + l] = k < n ? centres[t.lane_centre[k] * Dim + d] : inf;
          }
      // boxes: an empty one (a block or group past the centres) is [+inf, -inf], whose bound is +inf
      for (auto& x : t.block_lo) x = inf;
      for (auto& x : t.block_hi) x = -inf;
      for (auto& x : t.group_lo) x = inf;
      for (auto& x : t.group_hi) x = -inf;
      for (int k = 0; k < n; ++k) {
        const int b = k / kLanes, g = b / 8;
        for (int d = 0; d < Dim; ++d) {
          const float x = soa_[(b * Dim + d) * kLanes + k % kLanes];
          float& blo = t.block_lo[((b / 8) * Dim + d) * 8 + b % 8];
          float& bhi = t.block_hi[((b / 8) * Dim + d) * 8 + b % 8];
          float& glo = t.group_lo[((g / 8) * Dim + d) * 8 + g % 8];
          float& ghi = t.group_hi[((g / 8) * Dim + d) * 8 + g % 8];
          blo = x < blo ? x : blo;
          bhi = x > bhi ? x : bhi;
          glo = x < glo ? x : glo;
          ghi = x > ghi ? x : ghi;
        }
      }
    } else {
      for (int b = 0; b < kBlocks; ++b)
        for (int d = 0; d < Dim; ++d)
          for (int l = 0; l < kLanes; ++l) {
            const int c = b * kLanes + l;
            soa_[(b * Dim + d) * kLanes + l] = c < n ? centres[c * Dim + d] : inf;
          }
    }
  }

  int size() const { return n_; }

  /// Index of the centre nearest to v; ties go to the lowest index (n >= 1).
  int nearest(const float* v) const {
    EVITE_CTL_ASSERT(n_ >= 1);
    if constexpr (kPruned) {
      if (n_ > kPlainUpTo) {
        // an infinite or NaN component makes every distance infinite or NaN: the full scan answers 0
        if (!all_finite(v, Dim)) return 0;
#if defined(EVITE_CTL_X86_KERNELS)
        if (detail::cpu_has_avx2()) return detail::scan_pruned_avx2<MaxN, Dim>(soa_, this->layout_, blocks(), v);
        return detail::scan_pruned<MaxN, Dim>(soa_, this->layout_, blocks(), v);
#elif defined(EVITE_CTL_VECTOR_EXT)
        return detail::scan_pruned<MaxN, Dim>(soa_, this->layout_, blocks(), v);
#else
        return detail::scan_lanes_scalar<Dim>(soa_, this->layout_.lane_centre, blocks(), v);
#endif
      }
    }
#ifdef EVITE_CTL_X86_KERNELS
    if (detail::cpu_has_avx2()) return detail::scan_blocks_avx2<Dim>(soa_, blocks(), v);
    return detail::scan_blocks_sse2<Dim>(soa_, blocks(), v);
#else
    return detail::scan_blocks_scalar<Dim>(soa_, blocks(), v);
#endif
  }

  /// The raw layout and its blocks in use (for testing the kernels against each other); lane k holds centre
  /// lane_centre(k) (k itself unless the index is pruned and holds more than kPlainUpTo centres).
  const float* data() const { return soa_; }
  int blocks() const { return (n_ + kLanes - 1) / kLanes; }
  int lane_centre(int k) const {
    if constexpr (kPruned) return k < n_ ? this->layout_.lane_centre[k] : k;
    return k;
  }
  /// The k-d order and boxes of a pruned index (for testing its kernels against each other).
  const detail::PrunedLayout<MaxN, Dim>& pruned_layout() const {
    static_assert(kPruned, "only a pruned index has the layout");
    return this->layout_;
  }

 private:
  // order lanes [lo, hi) (centres lane_centre[lo..hi)) as a k-d tree whose leaves are the blocks of eight and, above,
  // the groups of 64: split at a multiple of the unit near the middle, along the dimension of widest spread
  void kd_order(const float* centres, int lo, int hi) {
    if constexpr (kPruned) {
      const int n = hi - lo;
      if (n <= kLanes) return;
      const int unit = n > 8 * kLanes ? 8 * kLanes : kLanes;
      const int mid = lo + unit * (((n + unit - 1) / unit) / 2);
      std::uint16_t* c = this->layout_.lane_centre;
      int dim = 0;
      float widest = -1.0f;
      for (int d = 0; d < Dim; ++d) {
        float mn = centres[c[lo] * Dim + d], mx = mn;
        for (int k = lo + 1; k < hi; ++k) {
          const float x = centres[c[k] * Dim + d];
          mn = x < mn ? x : mn;
          mx = x > mx ? x : mx;
        }
        if (mx - mn > widest) {
          widest = mx - mn;
          dim = d;
        }
      }
      // quickselect: afterwards no centre before mid has a larger coordinate `dim` than one from mid on
      int l = lo, r = hi - 1;
      while (l < r) {
        const float pivot = centres[c[l + (r - l) / 2] * Dim + dim];
        int i = l, j = r;
        while (i <= j) {
          while (centres[c[i] * Dim + dim] < pivot) ++i;
          while (centres[c[j] * Dim + dim] > pivot) --j;
          if (i <= j) {
            const std::uint16_t x = c[i];
            c[i] = c[j];
            c[j] = x;
            ++i;
            --j;
          }
        }
        if (mid <= j)
          r = j;
        else if (mid >= i)
          l = i;
        else
          break;
      }
      kd_order(centres, lo, mid);
      kd_order(centres, mid, hi);
    }
  }

  int n_ = 0;
  float soa_[kBlocks * Dim * kLanes] = {};
};

/// Incremental epsilon-clustering: a vector farther than epsilon from every
/// centre so far opens a new cluster centred on it; otherwise it belongs to
/// the nearest centre. Centres never move.
/// evolution::GrowingEpsilonClusters exists for phase 1's long streams: same labels, heap-grown, a k-d tree.
template <int MaxClusters, int Dim>
class FixedEpsilonClusters {
  static_assert(MaxClusters >= 1, "need room for at least one cluster");
  static_assert(Dim >= 1, "vectors need at least one dimension");

 public:
  using Centres = Eigen::Matrix<float, Dim, MaxClusters>;

  /// epsilon: the distance that opens a new cluster, in input units (> 0).
  explicit FixedEpsilonClusters(float epsilon = 1.0f) : epsilon_(epsilon) { centres_.setZero(); }

  /// Forget every cluster and set a new epsilon (> 0, finite).
  Status reset(float epsilon) {
    if (!(epsilon > 0.0f) || !all_finite(&epsilon, 1)) return Status::BadParameter;
    epsilon_ = epsilon;
    size_ = 0;
    centres_.setZero();
    return Status::Ok;
  }

  /// Assign v (Dim floats) to its cluster, opening a new one when needed;
  /// the index goes to *index. CapacityExceeded when a new cluster is
  /// needed and all MaxClusters are taken (nothing changes then).
  Status add(const float* v, int* index) {
    if (!all_finite(v, Dim)) return Status::NonFinite;
    if (size_ > 0) {
      const int c = nearest_centre<Dim>(centres_.data(), size_, v);
      const float d = squared_distance<Dim>(centres_.data() + c * Dim, v);
      if (d <= epsilon_ * epsilon_) {
        if (index) *index = c;
        return Status::Ok;
      }
    }
    if (size_ >= MaxClusters) return Status::CapacityExceeded;
    for (int d = 0; d < Dim; ++d) centres_(d, size_) = v[d];
    if (index) *index = size_;
    ++size_;
    return Status::Ok;
  }

  /// Nearest existing cluster of v, or -1 when there is none.
  int nearest(const float* v) const { return size_ == 0 ? -1 : nearest_centre<Dim>(centres_.data(), size_, v); }

  /// Number of clusters so far.
  int size() const { return size_; }
  /// The distance that opens a new cluster.
  float epsilon() const { return epsilon_; }
  /// Centre c (Dim floats).
  const float* centre(int c) const { return centres_.data() + c * Dim; }

 private:
  Centres centres_;
  float epsilon_;
  int size_ = 0;
};

}  // namespace evite::ctl
