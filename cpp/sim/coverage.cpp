#include "sim/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define EVITE_COVERAGE_AVX2 1
#endif

namespace evite::sim {

Coverage::Coverage(const Arena& arena, double radius)
    : n_(arena.grid),
      x0_(arena.xmin),
      y0_(arena.ymin),
      cell_(arena.square_side() / arena.grid),
      radius_(radius),
      centre_epoch_(size_t(arena.grid) * arena.grid, 0),
      centre_run_(size_t(arena.grid) * arena.grid, 0),
      epochs_(size_t(arena.grid) * arena.grid, 0),
      epoch_(size_t(arena.grid) * arena.grid, 0),
      cumulative_(size_t(arena.grid) * arena.grid, 0),
      lo_(arena.grid, 0),
      hi_(arena.grid, -1),
      span_lo_(arena.grid, 0),
      span_hi_(arena.grid, -1) {
  if (!(radius > 0) || !std::isfinite(radius)) throw std::invalid_argument("Coverage radius must be > 0 m");
}

void Coverage::clear_cumulative() {
  std::fill(cumulative_.begin(), cumulative_.end(), 0u);
  std::fill(centre_run_.begin(), centre_run_.end(), 0u);
  std::fill(epochs_.begin(), epochs_.end(), 0u);
  p1r_ = p2r_ = 0;
  p2e_ = 0;
  p1rc_ = p2rc_ = 0;
}

int Coverage::square_of(double x, double y) const {
  const double c = std::floor((x - x0_) / cell_), r = std::floor((y - y0_) / cell_);
  if (!(c >= 0 && c < n_ && r >= 0 && r < n_)) return -1;
  return int(r) * n_ + int(c);
}

void Coverage::row_span(int row, double x, double y, int* lo, int* hi) const {
  const double dy = y0_ + (row + 0.5) * cell_ - y;
  const double h2 = radius_ * radius_ - dy * dy;
  if (h2 < 0) {
    *lo = 0;
    *hi = -1;
    return;
  }
  const double h = std::sqrt(h2);
  // centre of column k at x0 + (k + 0.5) cell; inside when |centre - x| <= h
  int a = int(std::ceil((x - h - x0_) / cell_ - 0.5));
  int b = int(std::floor((x + h - x0_) / cell_ - 0.5));
  *lo = std::max(a, 0);
  *hi = std::min(b, n_ - 1);
}

namespace {

#ifdef EVITE_COVERAGE_AVX2
bool has_avx2() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
}

// Coverage::row_span for rows r .. r + 3, operation for operation: the same products, sums, square root,
// quotients and roundings of doubles, four lanes at a time (no fused multiply-add: the target adds AVX2 alone)
__attribute__((target("avx2"))) void spans4(int r, double x, double y, double x0, double y0, double cell,
                                             double radius, int n, int* lo, int* hi) {
  const __m256d rows = _mm256_set_pd(r + 3.5, r + 2.5, r + 1.5, r + 0.5);
  const __m256d vcell = _mm256_set1_pd(cell), half = _mm256_set1_pd(0.5);
  const __m256d dy = _mm256_sub_pd(_mm256_add_pd(_mm256_set1_pd(y0), _mm256_mul_pd(rows, vcell)), _mm256_set1_pd(y));
  const __m256d h2 = _mm256_sub_pd(_mm256_set1_pd(radius * radius), _mm256_mul_pd(dy, dy));
  const __m256d empty = _mm256_cmp_pd(h2, _mm256_setzero_pd(), _CMP_LT_OQ);
  const __m256d h = _mm256_sqrt_pd(_mm256_max_pd(h2, _mm256_setzero_pd()));
  const __m256d vx = _mm256_set1_pd(x), vx0 = _mm256_set1_pd(x0);
  const __m256d a = _mm256_round_pd(
      _mm256_sub_pd(_mm256_div_pd(_mm256_sub_pd(_mm256_sub_pd(vx, h), vx0), vcell), half), _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC);
  const __m256d b = _mm256_round_pd(
      _mm256_sub_pd(_mm256_div_pd(_mm256_sub_pd(_mm256_add_pd(vx, h), vx0), vcell), half), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  alignas(32) double av[4], bv[4];
  _mm256_store_pd(av, a);
  _mm256_store_pd(bv, b);
  const int none = _mm256_movemask_pd(empty);  // bit k: h2 < 0 on row r + k
  for (int k = 0; k < 4; ++k) {
    lo[k] = (none >> k) & 1 ? 0 : std::max(int(av[k]), 0);
    hi[k] = (none >> k) & 1 ? -1 : std::min(int(bv[k]), n - 1);
  }
}
#endif

}  // namespace

void Coverage::row_spans(int r0, int r1, double x, double y) {
  int row = r0;
#ifdef EVITE_COVERAGE_AVX2
  if (!scalar_spans_ && has_avx2()) {
    for (; row + 3 <= r1; row += 4) {
      spans4(row, x, y, x0_, y0_, cell_, radius_, n_, &span_lo_[size_t(row)], &span_hi_[size_t(row)]);
    }
  }
#endif
  for (; row <= r1; ++row) row_span(row, x, y, &span_lo_[size_t(row)], &span_hi_[size_t(row)]);
}

void Coverage::visit(int row, int col) {
  const size_t k = size_t(row) * n_ + col;
  const uint16_t v = epoch_[k];
  if (v == 0 && ++epochs_[k] == 2) ++p2e_;  // its first visit of this epoch
  if (v == 0) ++p1_;
  if (v == 1) ++p2_;
  if (v != UINT16_MAX) epoch_[k] = uint16_t(v + 1);
  if (cumulative_[k] == 0) ++p1r_;
  if (cumulative_[k] == 1) ++p2r_;
  ++cumulative_[k];
}

void Coverage::begin_epoch(double x, double y) {
  std::fill(epoch_.begin(), epoch_.end(), uint16_t(0));
  std::fill(lo_.begin(), lo_.end(), 0);
  std::fill(hi_.begin(), hi_.end(), -1);
  std::fill(centre_epoch_.begin(), centre_epoch_.end(), uint16_t(0));
  p1_ = p2_ = 0;
  p1c_ = p2c_ = 0;
  centre_square_ = -1;
  row_lo_ = n_;
  row_hi_ = -1;
  update(x, y);
}

void Coverage::update(double x, double y) {
  // the centre's square: one visit each time the centre enters it
  const int sq = square_of(x, y);
  if (sq != centre_square_ && sq >= 0) {
    const uint16_t v = centre_epoch_[size_t(sq)];
    if (v == 0) ++p1c_;
    if (v == 1) ++p2c_;
    if (v != UINT16_MAX) centre_epoch_[size_t(sq)] = uint16_t(v + 1);
    const uint32_t r = centre_run_[size_t(sq)]++;
    if (r == 0) ++p1rc_;
    if (r == 1) ++p2rc_;
  }
  centre_square_ = sq;
  // rows the disk can reach now
  int r0 = std::max(0, int(std::floor((y - radius_ - y0_) / cell_ - 0.5)));
  int r1 = std::min(n_ - 1, int(std::ceil((y + radius_ - y0_) / cell_ - 0.5)));
  const int first = std::min(r0, row_lo_), last = std::max(r1, row_hi_);
  int new_lo = n_, new_hi = -1;
  row_spans(r0, r1, x, y);
  for (int row = first; row <= last; ++row) {
    int lo = 0, hi = -1;
    if (row >= r0 && row <= r1) {
      lo = span_lo_[size_t(row)];
      hi = span_hi_[size_t(row)];
    }
    // columns in the new span but not in the old one have just been entered
    const int olo = lo_[row], ohi = hi_[row];
    if (olo > ohi) {
      for (int col = lo; col <= hi; ++col) visit(row, col);
    } else {
      for (int col = lo, end = std::min(hi, olo - 1); col <= end; ++col) visit(row, col);
      for (int col = std::max(lo, ohi + 1); col <= hi; ++col) visit(row, col);
    }
    lo_[row] = lo;
    hi_[row] = hi;
    if (lo <= hi) {
      new_lo = std::min(new_lo, row);
      new_hi = std::max(new_hi, row);
    }
  }
  row_lo_ = new_lo;  // n_ when no row is covered, so the next min() ignores it
  row_hi_ = new_hi;
}

}  // namespace evite::sim
