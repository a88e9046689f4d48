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

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define EVITE_CTL_X86_KERNELS 1

// eight floats / int32 in one GCC / Clang vector (one AVX register, two SSE ones)
typedef float F8 __attribute__((vector_size(32)));
typedef std::int32_t I8 __attribute__((vector_size(32)));

// The same lane sums in vector registers (each lane adds its dimensions in
// index order, no fused multiply-add), so every distance is the scalar
// scan's bit for bit. Branchless keeps per lane the first strictly smaller
// distance and its index, then takes the smallest over the lanes, ties to
// the lower index: the scalar scan's answer. Otherwise a block whose lanes
// are all no closer than the best so far is skipped with one test, and the
// others are scanned as the scalar code does.
// the eight lane sums of one block (through a pointer: a vector returned by
// value would change the ABI between the SSE2 and AVX2 callers)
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
    int best = lane_i[0];
    float best_d = lane_d[0];
    for (int l = 1; l < 8; ++l)
      if (lane_d[l] < best_d || (lane_d[l] == best_d && lane_i[l] < best)) {
        best_d = lane_d[l];
        best = lane_i[l];
      }
    // every lane at infinity (an infinite input): lane 0 still holds index 0
    return best;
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

}  // namespace detail

/// A structure-of-arrays copy of up to MaxN centres for nearest-centre search:
/// dimension d of centres 8k..8k+7 lies contiguous, so one pass computes eight
/// distances at once. Each lane sums its dimensions in index order with the
/// same single-precision operations as squared_distance, so the answer is that
/// of nearest_centre, bit for bit, on any target; padding lanes hold +inf and
/// are never chosen. On x86 the scan runs in vector registers (AVX2 when the
/// processor has it, chosen at run time); elsewhere it is portable scalar code.
template <int MaxN, int Dim>
class CentreIndex {
  static_assert(MaxN >= 1 && Dim >= 1, "need at least one centre of one dimension");

 public:
  static constexpr int kLanes = 8;
  static constexpr int kBlocks = (MaxN + kLanes - 1) / kLanes;

  /// Copies n <= MaxN centres stored centre by centre (centre c at centres + c * Dim).
  void build(const float* centres, int n) {
    EVITE_CTL_ASSERT(n >= 0 && n <= MaxN);
    n_ = n;
    const float inf = std::numeric_limits<float>::infinity();
    for (int b = 0; b < kBlocks; ++b)
      for (int d = 0; d < Dim; ++d)
        for (int l = 0; l < kLanes; ++l) {
          const int c = b * kLanes + l;
          soa_[(b * Dim + d) * kLanes + l] = c < n ? centres[c * Dim + d] : inf;
        }
  }

  int size() const { return n_; }

  /// Index of the centre nearest to v; ties go to the lowest index (n >= 1).
  int nearest(const float* v) const {
    EVITE_CTL_ASSERT(n_ >= 1);
#ifdef EVITE_CTL_X86_KERNELS
    if (detail::cpu_has_avx2()) return detail::scan_blocks_avx2<Dim>(soa_, blocks(), v);
    return detail::scan_blocks_sse2<Dim>(soa_, blocks(), v);
#else
    return detail::scan_blocks_scalar<Dim>(soa_, blocks(), v);
#endif
  }

  /// The raw layout and its blocks in use (for testing the kernels against each other).
  const float* data() const { return soa_; }
  int blocks() const { return (n_ + kLanes - 1) / kLanes; }

 private:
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
