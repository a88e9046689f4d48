// Epsilon-clustering and nearest-centre lookup.
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "check.hpp"
#include "evite/controller/clustering.hpp"
#include "evite/controller/rng.hpp"

using namespace evite::ctl;

TEST_CASE("epsilon_clustering_opens_clusters_beyond_epsilon") {
  FixedEpsilonClusters<3, 2> e(10.0f);
  int idx = -1;
  const float a[2] = {0, 0}, b[2] = {6, 8}, c[2] = {6.1f, 8}, d[2] = {-20, 0}, f[2] = {100, 100};
  CHECK(e.add(a, &idx) == Status::Ok && idx == 0);
  CHECK(e.add(b, &idx) == Status::Ok && idx == 0);  // distance exactly epsilon: same cluster
  CHECK(e.add(c, &idx) == Status::Ok && idx == 1);  // 10.06 from centre 0, which never moved
  CHECK(e.add(d, &idx) == Status::Ok && idx == 2);
  CHECK_EQ(e.size(), 3);
  CHECK(e.add(f, &idx) == Status::CapacityExceeded);
  CHECK_EQ(e.size(), 3);
  CHECK_EQ(e.nearest(f), 1);
  const float near_a[2] = {1, 1};
  CHECK(e.add(near_a, &idx) == Status::Ok && idx == 0);  // full, but no new cluster needed
  const float nan2[2] = {0, __builtin_nanf("")};
  CHECK(e.add(nan2, &idx) == Status::NonFinite);
  CHECK(e.reset(-1.0f) == Status::BadParameter);
  CHECK(e.reset(0.0f) == Status::BadParameter && e.size() == 3);  // epsilon > 0; a refused reset forgets nothing
  CHECK(e.reset(-0.0f) == Status::BadParameter && e.size() == 3);
  CHECK(e.reset(5.0f) == Status::Ok && e.size() == 0 && e.nearest(a) == -1);
}

TEST_CASE("nearest_centre_ties_go_to_lowest_index") {
  const float centres[3 * 2] = {1, 0, -1, 0, 0, 5};
  const float v[2] = {0, 0};
  CHECK_EQ(nearest_centre<2>(centres, 3, v), 0);
  const float w[2] = {-0.5f, 0};
  CHECK_EQ(nearest_centre<2>(centres, 3, w), 1);
}

// the plain full scan, the oracle for the hinted, early-exit search
template <int Dim>
static int full_scan(const float* centres, int n, const float* v) {
  int best = 0;
  float best_d = squared_distance<Dim>(centres, v);
  for (int c = 1; c < n; ++c) {
    const float d = squared_distance<Dim>(centres + c * Dim, v);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

TEST_CASE("hinted_search_equals_a_full_scan") {
  // random centres on a coarse lattice (many exact ties) and random queries, every hint
  evite::ctl::PortableRng rng(7);
  constexpr int kN = 40, kDim = 8;
  float centres[kN * kDim];
  int mismatches = 0, ties = 0;
  for (int trial = 0; trial < 200; ++trial) {
    for (float& x : centres) x = float(rng.below(4)) * 100.0f;
    float v[kDim];
    for (float& x : v) x = float(rng.below(7)) * 50.0f;
    const int want = full_scan<kDim>(centres, kN, v);
    for (int c = 0; c < kN; ++c)
      if (c != want && squared_distance<kDim>(centres + c * kDim, v) == squared_distance<kDim>(centres + want * kDim, v)) ++ties;
    for (int hint = -1; hint < kN; ++hint) mismatches += nearest_centre<kDim>(centres, kN, v, hint) != want;
    // the vectorised index, over every prefix of the centres (padding lanes included)
    for (int n = 1; n <= kN; n += 3) {
      evite::ctl::CentreIndex<kN, kDim> index;
      index.build(centres, n);
      mismatches += index.nearest(v) != full_scan<kDim>(centres, n, v);
    }
  }
  CHECK_EQ(mismatches, 0);
  CHECK(ties > 0);  // the lattice does produce ties, so the tie rule was exercised
}

TEST_CASE("index_matches_a_full_scan_on_spread_centres") {
  // 600 centres in clumps over the IR range (several blocks and a partial one), queries anywhere
  evite::ctl::PortableRng rng(11);
  constexpr int kN = 600, kDim = 8;
  static float centres[kN * kDim];
  for (int c = 0; c < kN; ++c) {
    const float base = float(rng.below(8)) * 500.0f;
    for (int d = 0; d < kDim; ++d) centres[c * kDim + d] = base + rng.uniform01() * 400.0f * float(1 + d % 3);
  }
  static evite::ctl::CentreIndex<kN, kDim> index;
  index.build(centres, kN);
  int mismatches = 0;
  for (int q = 0; q < 2000; ++q) {
    float v[kDim];
    for (float& x : v) x = rng.uniform01() * 4095.0f;
    mismatches += index.nearest(v) != full_scan<kDim>(centres, kN, v);
  }
  CHECK_EQ(mismatches, 0);
}

TEST_CASE("every_kernel_gives_the_full_scan_answer") {
  // lattice centres (exact ties across lanes and blocks) and a partial last block;
  // the portable scan always, the x86 vector scans where this processor runs them
  evite::ctl::PortableRng rng(5);
  constexpr int kN = 77, kDim = 8;
  static float centres[kN * kDim];
  int mismatches = 0, kernels_run = 0;
  for (int trial = 0; trial < 300; ++trial) {
    for (float& x : centres) x = float(rng.below(3)) * 100.0f;
    const int n = 1 + int(rng.below(kN));
    evite::ctl::CentreIndex<kN, kDim> index;
    index.build(centres, n);
    float v[kDim];
    for (float& x : v) x = float(rng.below(5)) * 50.0f;
    const int want = full_scan<kDim>(centres, n, v);
    mismatches += evite::ctl::detail::scan_blocks_scalar<kDim>(index.data(), index.blocks(), v) != want;
    ++kernels_run;
#ifdef EVITE_CTL_X86_KERNELS
    mismatches += evite::ctl::detail::scan_blocks_sse2<kDim>(index.data(), index.blocks(), v) != want;
    ++kernels_run;
    if (evite::ctl::detail::cpu_has_avx2()) {
      mismatches += evite::ctl::detail::scan_blocks_avx2<kDim>(index.data(), index.blocks(), v) != want;
      ++kernels_run;
    }
#endif
    mismatches += index.nearest(v) != want;
  }
  CHECK_EQ(mismatches, 0);
  CHECK(kernels_run >= 300);
}

// centres for the pruned index: uniform over the IR range, a coarse lattice (duplicates, exact ties across blocks
// and groups), clumps, a line (seven dimensions constant), all alike (every box a point), and some so far out that
// distances and bounds overflow to infinity
static void fill_centres(float* centres, int n, int kind, evite::ctl::PortableRng* rng) {
  constexpr int kDim = 8;
  for (int c = 0; c < n; ++c) {
    const float base = float(rng->below(6)) * 600.0f;
    const float along = rng->uniform01() * 4095.0f;
    for (int d = 0; d < kDim; ++d) {
      float& x = centres[c * kDim + d];
      switch (kind) {
        case 0: x = rng->uniform01() * 4095.0f; break;
        case 1: x = float(rng->below(3)) * 100.0f; break;
        case 2: x = base + rng->uniform01() * 150.0f * float(1 + d % 3); break;
        case 3: x = d == 2 ? along : 7.0f; break;
        case 4: x = 1234.5f; break;
        default: x = rng->below(3) == 0 ? (rng->uniform01() - 0.5f) * 3e38f : rng->uniform01() * 4095.0f; break;
      }
    }
  }
}

// a query for those centres: near a centre, on the lattice, anywhere, or far outside every box
static void fill_query(float* v, const float* centres, int n, int kind, evite::ctl::PortableRng* rng) {
  constexpr int kDim = 8;
  const int c = int(rng->below(uint32_t(n)));
  const int how = int(rng->below(4));
  for (int d = 0; d < kDim; ++d) {
    if (kind == 1 && how != 3) v[d] = float(rng->below(5)) * 50.0f;
    else if (how == 0 || how == 1) v[d] = centres[c * kDim + d] + 40.0f * (rng->uniform01() - 0.5f);
    else if (how == 2) v[d] = rng->uniform01() * 4095.0f;
    else v[d] = (rng->uniform01() - 0.5f) * 2.0e5f;
  }
}

TEST_CASE("pruned_index_matches_a_full_scan") {
  // the host build's capacity: k-d ordered blocks with bounding boxes above kPlainUpTo centres in use
  constexpr int kN = 1280, kDim = 8;
  using Index = evite::ctl::CentreIndex<kN, kDim>;
  static_assert(Index::kPruned, "the host capacity is pruned");
  static float centres[kN * kDim];
  static Index index;
  evite::ctl::PortableRng rng(29);
  const int sizes[] = {1, 8, 33, 65, 100, 192, 193, 200, 511, 513, 660, 1279, 1280};
  int mismatches = 0, queries = 0, ties = 0;
  for (int kind = 0; kind < 6; ++kind)
    for (int n : sizes) {
      fill_centres(centres, n, kind, &rng);
      index.build(centres, n);
      // every centre in exactly one lane
      static bool seen[kN];
      for (int c = 0; c < n; ++c) seen[c] = false;
      for (int k = 0; k < n; ++k) {
        const int c = index.lane_centre(k);
        CHECK(c >= 0 && c < n && !seen[c]);
        if (c >= 0 && c < n) seen[c] = true;
      }
      for (int q = 0; q < 150; ++q) {
        float v[kDim];
        fill_query(v, centres, n, kind, &rng);
        const int want = full_scan<kDim>(centres, n, v);
        for (int c = want + 1; c < n && kind == 1; ++c)
          ties += squared_distance<kDim>(centres + c * kDim, v) == squared_distance<kDim>(centres + want * kDim, v);
        mismatches += index.nearest(v) != want;
        ++queries;
      }
    }
  CHECK_EQ(mismatches, 0);
  CHECK_EQ(queries, 6 * 13 * 150);
  CHECK(ties > 0);  // the lattice's queries tie, so the tie rule was exercised
}

TEST_CASE("pruned_index_ties_go_to_the_lowest_index_across_groups") {
  // the same point many times over, scattered by the k-d order over blocks and groups: the lowest index wins
  constexpr int kN = 1280, kDim = 8;
  static float centres[kN * kDim];
  static evite::ctl::CentreIndex<kN, kDim> index;
  evite::ctl::PortableRng rng(31);
  int mismatches = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 200 + int(rng.below(1081));
    for (int c = 0; c < n; ++c)
      for (int d = 0; d < kDim; ++d) centres[c * kDim + d] = float(rng.below(2)) * 1000.0f + float(d);
    index.build(centres, n);
    for (int q = 0; q < 64; ++q) {
      float v[kDim];
      for (int d = 0; d < kDim; ++d) v[d] = float(rng.below(3)) * 500.0f + float(d);  // equidistant from many
      mismatches += index.nearest(v) != full_scan<kDim>(centres, n, v);
    }
  }
  CHECK_EQ(mismatches, 0);
}

TEST_CASE("pruned_index_answers_a_full_scan_for_overflowing_and_non_finite_queries") {
  constexpr int kN = 1280, kDim = 8;
  static float centres[kN * kDim];
  static evite::ctl::CentreIndex<kN, kDim> index;
  evite::ctl::PortableRng rng(37);
  fill_centres(centres, 700, 0, &rng);
  index.build(centres, 700);
  const float inf = std::numeric_limits<float>::infinity();
  const float values[] = {1e19f, -1e19f, 3e38f, inf, -inf, __builtin_nanf("")};
  int mismatches = 0;
  for (float x : values)
    for (int at = -1; at < kDim; ++at) {
      // every component x, or one component x and the others near a centre
      float v[kDim];
      for (int d = 0; d < kDim; ++d) v[d] = at < 0 || d == at ? x : centres[5 * kDim + d];
      mismatches += index.nearest(v) != full_scan<kDim>(centres, 700, v);
    }
  CHECK_EQ(mismatches, 0);
}

TEST_CASE("every_pruned_kernel_gives_the_full_scan_answer") {
  // the pruned search compiled for any target (SSE2 here), for AVX2 where this processor runs it, and the portable
  // full scan over the k-d ordered lanes
  constexpr int kN = 300, kDim = 8;
  using Index = evite::ctl::CentreIndex<kN, kDim>;
  static_assert(Index::kPruned, "above kPlainUpTo");
  static float centres[kN * kDim];
  static Index index;
  evite::ctl::PortableRng rng(41);
  int mismatches = 0, kernels_run = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int kind = trial % 6;
    const int n = 33 + int(rng.below(kN - 32));
    fill_centres(centres, n, kind, &rng);
    index.build(centres, n);
    float v[kDim];
    fill_query(v, centres, n, kind, &rng);
    const int want = full_scan<kDim>(centres, n, v);
    const auto& t = index.pruned_layout();
    mismatches += evite::ctl::detail::scan_lanes_scalar<kDim>(index.data(), t.lane_centre, index.blocks(), v) != want;
    ++kernels_run;
#ifdef EVITE_CTL_VECTOR_EXT
    mismatches += evite::ctl::detail::scan_pruned<kN, kDim>(index.data(), t, index.blocks(), v) != want;
    ++kernels_run;
#endif
#ifdef EVITE_CTL_X86_KERNELS
    if (evite::ctl::detail::cpu_has_avx2()) {
      mismatches += evite::ctl::detail::scan_pruned_avx2<kN, kDim>(index.data(), t, index.blocks(), v) != want;
      ++kernels_run;
    }
#endif
    mismatches += index.nearest(v) != want;
  }
  CHECK_EQ(mismatches, 0);
  CHECK(kernels_run >= 200);
}

TEST_CASE("a_hint_out_of_range_is_ignored") {
  // three centres in memory, two in use: a hint at n names no centre, and the answer is among the first two
  const float centres[3 * 2] = {4, 0, 0, 3, 1, 1};
  const float v[2] = {1, 1};
  for (int hint : {-1, 2, 3}) CHECK_EQ(nearest_centre<2>(centres, 2, v, hint), 1);
  CHECK_EQ(nearest_centre<2>(centres, 2, v, 0), 1);
  CHECK_EQ(nearest_centre<2>(centres, 3, v, 1), 2);
}

TEST_CASE("the_lane_scan_reads_only_the_blocks_in_use") {
  // two blocks of lanes, one in use: the exact match in the second block is not one of the centres searched
  constexpr int kDim = 2;
  float soa[2 * kDim * 8];
  std::uint16_t lane_centre[16];
  for (int b = 0; b < 2; ++b)
    for (int l = 0; l < 8; ++l) {
      soa[(b * kDim + 0) * 8 + l] = b == 1 && l == 0 ? 0.0f : 10.0f + float(l);
      soa[(b * kDim + 1) * 8 + l] = 0.0f;
      lane_centre[b * 8 + l] = std::uint16_t(b == 1 ? (l == 0 ? 0 : 8 + l) : 1 + l);
    }
  const float v[kDim] = {0, 0};
  CHECK_EQ(evite::ctl::detail::scan_lanes_scalar<kDim>(soa, lane_centre, 1, v), 1);
  CHECK_EQ(evite::ctl::detail::scan_lanes_scalar<kDim>(soa, lane_centre, 2, v), 0);
}

#ifdef EVITE_CTL_X86_KERNELS
#include <cpuid.h>

TEST_CASE("the_avx2_kernels_run_where_the_processor_has_avx2") {
  // AVX2 as the processor reports it (CPUID leaf 7) and the system saves its registers (OSXSAVE, XCR0's SSE and AVX
  // state): the dispatch must agree, or a machine without it runs AVX2 code and one with it never does
  unsigned a = 0, b = 0, c = 0, d = 0;
  bool avx2 = false;
  if (__get_cpuid(1, &a, &b, &c, &d) && (c & bit_OSXSAVE) && (c & bit_AVX)) {
    unsigned lo = 0, hi = 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    if ((lo & 6u) == 6u && __get_cpuid_count(7, 0, &a, &b, &c, &d)) avx2 = (b & bit_AVX2) != 0;
  }
  CHECK_EQ(evite::ctl::detail::cpu_has_avx2(), avx2);
}
#endif

// centres for the k-d order: k clumps of eight along dimension 5, 0.01 apart (every spread below 1), the other
// dimensions 100 plus noise below 0.001, the clumps interleaved by index
static void fill_clumps(float* centres, int k, int n) {
  constexpr int kDim = 8;
  evite::ctl::PortableRng rng(43);
  for (int c = 0; c < n; ++c)
    for (int d = 0; d < kDim; ++d)
      centres[c * kDim + d] = d == 5 ? 0.01f * float((c * 7) % k) : 100.0f + 0.001f * rng.uniform01();
}

TEST_CASE("the_kd_order_keeps_each_clump_of_eight_in_one_block") {
  // the k-d order splits at multiples of a block along the widest dimension (here always dimension 5), so each block
  // holds one clump: its box in dimension 5 is a point; each lane holds its centre's coordinates
  constexpr int kN = 1280, kDim = 8;
  static float centres[kN * kDim];
  static evite::ctl::CentreIndex<kN, kDim> index;
  int mixed = 0, wrong_lanes = 0;
  for (int k : {25, 33, 100, 160}) {
    const int n = 8 * k;
    fill_clumps(centres, k, n);
    index.build(centres, n);
    const auto& t = index.pruned_layout();
    for (int b = 0; b < n / 8; ++b) {
      const int at = ((b / 8) * kDim + 5) * 8 + b % 8;
      mixed += t.block_lo[at] != t.block_hi[at];
      for (int l = 1; l < 8; ++l)
        mixed += centres[index.lane_centre(8 * b + l) * kDim + 5] != centres[index.lane_centre(8 * b) * kDim + 5];
    }
    for (int lane = 0; lane < n; ++lane)
      for (int d = 0; d < kDim; ++d)
        wrong_lanes += index.data()[((lane / 8) * kDim + d) * 8 + lane % 8] != centres[index.lane_centre(lane) * kDim + d];
  }
  CHECK_EQ(mixed, 0);
  CHECK_EQ(wrong_lanes, 0);
}

// the pruned index of capacity kN at sizes on the lanes', blocks' and groups' boundaries, against a full scan: every
// kernel, queries of every kind and queries so far out that every distance overflows to infinity; each lane holds
// its centre, and a padding lane +inf and its own number
template <int kN>
static int pruned_boundary_mismatches(const int* sizes, int count, float* centres) {
  constexpr int kDim = 8;
  using Index = evite::ctl::CentreIndex<kN, kDim>;
  static_assert(Index::kPruned, "above kPlainUpTo");
  static Index index;
  evite::ctl::PortableRng rng(47 + kN);
  int mismatches = 0;
  for (int s = 0; s < count; ++s)
    for (int kind = 0; kind < 6; ++kind) {
      const int n = sizes[s];
      fill_centres(centres, n, kind, &rng);
      index.build(centres, n);
      for (int lane = 0; lane < 8 * index.blocks(); ++lane)
        for (int d = 0; d < kDim; ++d) {
          const float x = index.data()[((lane / 8) * kDim + d) * 8 + lane % 8];
          if (lane < n) mismatches += x != centres[index.lane_centre(lane) * kDim + d];
          else mismatches += x != std::numeric_limits<float>::infinity() || index.lane_centre(lane) != lane;
        }
      const auto& t = index.pruned_layout();
      for (int q = 0; q < 24; ++q) {
        float v[kDim];
        if (q < 4) {
          for (int d = 0; d < kDim; ++d) v[d] = (q % 2 ? -1e19f : 1e19f) * float(1 + (d + q) % 3);
        } else {
          fill_query(v, centres, n, kind, &rng);
        }
        const int want = full_scan<kDim>(centres, n, v);
        mismatches += index.nearest(v) != want;
        mismatches += evite::ctl::detail::scan_lanes_scalar<kDim>(index.data(), t.lane_centre, index.blocks(), v) != want;
#ifdef EVITE_CTL_VECTOR_EXT
        mismatches += evite::ctl::detail::scan_pruned<kN, kDim>(index.data(), t, index.blocks(), v) != want;
#endif
#ifdef EVITE_CTL_X86_KERNELS
        if (evite::ctl::detail::cpu_has_avx2())
          mismatches += evite::ctl::detail::scan_pruned_avx2<kN, kDim>(index.data(), t, index.blocks(), v) != want;
#endif
      }
    }
  return mismatches;
}

TEST_CASE("pruned_index_at_the_lane_block_and_group_boundaries") {
  // 300 centres of capacity: 38 blocks, the last group of six; 512: 64 blocks, eight groups, one full row of groups
  constexpr int kDim = 8;
  static float centres[512 * kDim];
  const int lanes = evite::ctl::CentreIndex<300, kDim>::kLanes, plain = evite::ctl::CentreIndex<300, kDim>::kPlainUpTo;
  const int small[] = {1, lanes, lanes + 1, 8 * lanes, 8 * lanes + 1, plain, plain + 1, 200, 256, 257, 289, 296, 297,
                       299, 300};
  const int large[] = {plain + 1, 448, 449, 505, 511, 512};
  CHECK_EQ(pruned_boundary_mismatches<300>(small, int(sizeof small / sizeof *small), centres), 0);
  CHECK_EQ(pruned_boundary_mismatches<512>(large, int(sizeof large / sizeof *large), centres), 0);
}

TEST_CASE("each_box_is_the_bounding_box_of_its_lanes") {
  // a pruned index of 300 centres of capacity (38 blocks, five groups): block b's box in each dimension is the
  // smallest and largest coordinate of its lanes in use, group g's those of its blocks; a box past the centres is
  // [+inf, -inf] and a padding lane holds 0xFFFF
  constexpr int kN = 300, kDim = 8;
  using Index = evite::ctl::CentreIndex<kN, kDim>;
  static float centres[kN * kDim];
  static Index index;
  evite::ctl::PortableRng rng(53);
  const float inf = std::numeric_limits<float>::infinity();
  int wrong = 0;
  for (int n : {193, 250, 300})
    for (int kind = 0; kind < 6; ++kind) {
      fill_centres(centres, n, kind, &rng);
      index.build(centres, n);
      const auto& t = index.pruned_layout();
      for (int d = 0; d < kDim; ++d) {
        float group_lo[8], group_hi[8];
        for (int g = 0; g < 8; ++g) {
          group_lo[g] = inf;
          group_hi[g] = -inf;
        }
        for (int b = 0; b < 8 * ((Index::kBlocks + 7) / 8); ++b) {
          float lo = inf, hi = -inf;
          for (int l = 0; l < 8 && 8 * b + l < n; ++l) {
            const float x = centres[index.lane_centre(8 * b + l) * kDim + d];
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
          }
          const int at = ((b / 8) * kDim + d) * 8 + b % 8;
          wrong += t.block_lo[at] != lo || t.block_hi[at] != hi;
          group_lo[b / 8] = lo < group_lo[b / 8] ? lo : group_lo[b / 8];
          group_hi[b / 8] = hi > group_hi[b / 8] ? hi : group_hi[b / 8];
        }
        for (int g = 0; g < 8; ++g) wrong += t.group_lo[d * 8 + g] != group_lo[g] || t.group_hi[d * 8 + g] != group_hi[g];
      }
      for (int k = n; k < 8 * Index::kBlocks; ++k) wrong += t.lane_centre[k] != 0xFFFFu;
    }
  CHECK_EQ(wrong, 0);
}

// the splits of lanes [lo, hi) of a pruned index that break the k-d order's rule: above a block, split at the
// multiple of the unit (a group above 64 lanes, a block below) nearest the middle, the lower on a tie, along the
// dimension of widest spread, the lowest on a tie, so that no centre before the split has a larger coordinate in that
// dimension than one after it
template <class Index>
static int kd_rule_breaks(const Index& index, const float* centres, int dim, int lo, int hi) {
  const int n = hi - lo;
  if (n <= 8) return 0;
  const int unit = n > 64 ? 64 : 8;
  int mid = lo + unit;
  for (int m = lo + unit; m < hi; m += unit)
    if (std::abs(2 * (m - lo) - n) < std::abs(2 * (mid - lo) - n)) mid = m;
  const float inf = std::numeric_limits<float>::infinity();
  int axis = 0;
  float widest = -inf;
  for (int d = 0; d < dim; ++d) {
    float mn = inf, mx = -inf;
    for (int k = lo; k < hi; ++k) {
      const float x = centres[index.lane_centre(k) * dim + d];
      mn = x < mn ? x : mn;
      mx = x > mx ? x : mx;
    }
    if (mx - mn > widest) {
      widest = mx - mn;
      axis = d;
    }
  }
  float left = -inf, right = inf;
  for (int k = lo; k < hi; ++k) {
    const float x = centres[index.lane_centre(k) * dim + axis];
    if (k < mid) left = x > left ? x : left;
    else right = x < right ? x : right;
  }
  return (left > right) + kd_rule_breaks(index, centres, dim, lo, mid) + kd_rule_breaks(index, centres, dim, mid, hi);
}

TEST_CASE("the_kd_order_is_the_tree_its_rule_gives") {
  // centres of every kind (the lattice's duplicates and equal spreads test both ties) at sizes whose splits fall on
  // and between the groups' and blocks' boundaries
  constexpr int kN = 512, kDim = 8;
  static float centres[kN * kDim];
  static evite::ctl::CentreIndex<kN, kDim> index;
  evite::ctl::PortableRng rng(59);
  int breaks = 0;
  for (int n : {193, 255, 319, 320, 383, 449, 512})
    for (int kind = 0; kind < 6; ++kind) {
      fill_centres(centres, n, kind, &rng);
      index.build(centres, n);
      breaks += kd_rule_breaks(index, centres, kDim, 0, n);
    }
  CHECK_EQ(breaks, 0);
}

#ifdef EVITE_CTL_VECTOR_EXT
TEST_CASE("a_box_bound_sums_the_squared_gaps_in_every_dimension") {
  // eight boxes in three dimensions, and a query inside some intervals, outside others: box k's bound is the sum over
  // the dimensions of the squared distance from the query to the box's interval (0 inside it), +inf for an empty box
  constexpr int kDim = 3;
  const float inf = std::numeric_limits<float>::infinity();
  float lo[kDim * 8], hi[kDim * 8];
  for (int d = 0; d < kDim; ++d)
    for (int k = 0; k < 8; ++k) {
      lo[d * 8 + k] = float(k) + float(d);
      hi[d * 8 + k] = float(k) + float(d) + 0.5f;
    }
  lo[2 * 8 + 7] = inf;
  hi[2 * 8 + 7] = -inf;
  const float v[kDim] = {3.25f, 0.0f, 10.0f};
  evite::ctl::detail::F8 q[kDim];
  for (int d = 0; d < kDim; ++d) q[d] = evite::ctl::detail::F8{} + v[d];
  evite::ctl::detail::F8 out;
  evite::ctl::detail::box_bounds<kDim>(lo, hi, q, &out);
  for (int k = 0; k < 8; ++k) {
    float want = 0.0f;
    for (int d = 0; d < kDim; ++d) {
      const float l = lo[d * 8 + k], h = hi[d * 8 + k];
      const float gap = v[d] < l ? l - v[d] : v[d] > h ? v[d] - h : 0.0f;
      want = want + gap * gap;
    }
    CHECK_EQ(out[k], want);
  }
  CHECK_EQ(out[3], 4.0f * 4.0f + 4.5f * 4.5f);  // 0 in dimension 0 (3.25 in [3, 3.5]), gaps of 4 and 4.5 in the next two
  CHECK_EQ(out[7], inf);
}
#endif

TEST_MAIN()
