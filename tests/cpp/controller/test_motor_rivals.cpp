// Motor draws are checked against the cluster's rivals only (the centres that may be as near as its own to a point
// of its box): a draw is kept exactly when its nearest motor centre, by a full scan, is the cluster's own.
#include <cstdint>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/table_file.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;

using C = Controller<2, 32, 8, 8>;

// n_a motor clusters of one kind: 0 random centres and boxes (overlapping), 1 a coarse lattice (duplicate centres,
// ties on the bisectors, boxes reaching over the neighbours), 2 a spiral of isolated boxes (the benchmark's), 3 tiny
// and large coordinates, 4 boxes near the origin with some centres so far out that float distances overflow (they
// all become infinite and tie, the lowest index winning)
static Outcome configure_kind(C* c, int kind, int n_a, PortableRng* r) {
  const float s[2 * 8] = {0, 0, 0, 0, 0, 0, 0, 0, 1000, 0, 0, 0, 0, 0, 0, 0};
  float m[32 * 2], lo[32 * 2], hi[32 * 2];
  for (int j = 0; j < n_a; ++j)
    for (int d = 0; d < 2; ++d) {
      float centre, below, above;
      switch (kind) {
        case 0:
          centre = -1000.0f + 2000.0f * r->uniform01();
          below = 400.0f * r->uniform01();
          above = 400.0f * r->uniform01();
          break;
        case 1:
          centre = 100.0f * static_cast<float>(r->below(4));
          below = 50.0f * static_cast<float>(r->below(4));
          above = 50.0f * static_cast<float>(r->below(4));
          break;
        case 2:
          centre = -900.0f + 150.0f * static_cast<float>(d == 0 ? j % 12 : j / 12);
          below = above = 60.0f;
          break;
        case 3:
          centre = (r->below(2) == 0 ? 1e-20f : 3e4f) * (r->uniform01() - 0.5f);
          below = centre * centre * r->uniform01() + 1e-25f;
          above = 1e-3f * r->uniform01();
          break;
        default: {
          const float far[4] = {1e19f, 2.5e35f, 1e37f, 1.7e38f};  // 1e19: near enough not to overflow
          centre = far[r->below(4)] * (r->uniform01() < 0.5f ? -1.0f : 1.0f) * (0.5f + r->uniform01());
          below = above = 100.0f * r->uniform01();
          break;
        }
      }
      m[2 * j + d] = centre;
      lo[2 * j + d] = kind == 4 ? -600.0f + 150.0f * static_cast<float>(j % 8) - below : centre - below;
      hi[2 * j + d] = kind == 4 ? -600.0f + 150.0f * static_cast<float>(j % 8) + above : centre + above;
    }
  ControllerParams p = evite_test::params(8, 8);
  return c->configure(p, 2, n_a, s, m, lo, hi);
}

// points of cluster j's box: its corners, edge midpoints, a lattice of sixteenths, and draws as a step makes them
// (lo + u (hi - lo), u on the grid k 2^-24, its extremes included); returns how many disagreed with a full scan
// hinted with j, the test a draw had before the rivals (it differs from classify_motor only for a NaN draw, which
// keeps the hint)
static int disagreements(const C& c, int j, PortableRng* r, int* kept, int* refused) {
  const float* lo = c.box_lo(j);
  const float* hi = c.box_hi(j);
  int bad = 0;
  auto check = [&](const float v[2]) {
    const bool keep = c.keeps_draw(j, v);
    bad += keep != (nearest_centre<2>(c.motor_centre(0), c.n_action_clusters(), v, j) == j);
    ++(keep ? *kept : *refused);
  };
  for (int a = 0; a <= 16; ++a)
    for (int b = 0; b <= 16; ++b) {
      const float v[2] = {lo[0] + (hi[0] - lo[0]) * (static_cast<float>(a) / 16.0f),
                          lo[1] + (hi[1] - lo[1]) * (static_cast<float>(b) / 16.0f)};
      check(v);
    }
  const float last = 1.0f - 1.0f / 16777216.0f;
  for (int t = 0; t < 300; ++t) {
    float u[2] = {r->uniform01(), r->uniform01()};
    if (t < 4) {
      u[0] = (t & 1) ? last : 0.0f;
      u[1] = (t & 2) ? last : 0.0f;
    }
    const float v[2] = {lo[0] + u[0] * (hi[0] - lo[0]), lo[1] + u[1] * (hi[1] - lo[1])};
    check(v);
  }
  return bad;
}

TEST_CASE("a_draw_is_kept_exactly_when_its_nearest_centre_is_the_clusters") {
  PortableRng r(43);
  static C c(1);
  int bad = 0, kept = 0, refused = 0, rivalries = 0;
  for (int kind = 0; kind < 5; ++kind)
    for (int trial = 0; trial < 12; ++trial) {
      const int n_a = 1 + static_cast<int>(r.below(32));
      CHECK(configure_kind(&c, kind, n_a, &r).ok());
      for (int j = 0; j < n_a; ++j) {
        CHECK(!c.is_rival(j, j));
        for (int k = 0; k < n_a; ++k) rivalries += c.is_rival(j, k);
        bad += disagreements(c, j, &r, &kept, &refused);
      }
    }
  CHECK_EQ(bad, 0);
  CHECK(kept > 0 && refused > 0 && rivalries > 0);  // both answers, and rivals, occur
}

TEST_CASE("isolated_boxes_have_no_rivals_and_overlapping_ones_do") {
  PortableRng r(47);
  static C c(1);
  CHECK(configure_kind(&c, 2, 24, &r).ok());
  for (int j = 0; j < 24; ++j)
    for (int k = 0; k < 24; ++k) CHECK(!c.is_rival(j, k));
  // two clusters whose boxes cover each other's centre: each is the other's rival
  const float s[2 * 8] = {};
  const float m[2 * 2] = {0, 0, 100, 0};
  const float lo[2 * 2] = {-10, -10, -10, -10};
  const float hi[2 * 2] = {110, 10, 110, 10};
  CHECK(c.configure(evite_test::params(8, 8), 1, 2, s, m, lo, hi).ok());
  CHECK(c.is_rival(0, 1) && c.is_rival(1, 0));
  // a box that ends short of the bisector (x = 50) by less than the margin still counts the neighbour a rival
  const float hi_short[2 * 2] = {49.9999f, 10, 110, 10};
  CHECK(c.configure(evite_test::params(8, 8), 1, 2, s, m, lo, hi_short).ok());
  CHECK(c.is_rival(0, 1));
  const float hi_clear[2 * 2] = {40, 10, 110, 10};
  CHECK(c.configure(evite_test::params(8, 8), 1, 2, s, m, lo, hi_clear).ok());
  CHECK(!c.is_rival(0, 1));
}

TEST_CASE("distances_that_overflow_tie_so_far_clusters_are_rivals") {
  // the fuzzer's table: centre 0 at y = -1.7e38, cluster 1's box near the origin with its centre at x = -2.5e35;
  // from that box both float distances overflow to infinity and tie, so centre 0 is every draw's nearest
  static C c(1);
  const float s[2 * 8] = {};
  const float m[2 * 2] = {-500.0f, -1.7147e38f, -2.53124e35f, 0.0f};
  const float lo[2 * 2] = {-600.0f, -100.012f, 400.0f, -100.0f};
  const float hi[2 * 2] = {-400.0f, 100.0f, 600.0f, 100.0f};
  CHECK(c.configure(evite_test::params(8, 8), 1, 2, s, m, lo, hi).ok());
  CHECK(c.is_rival(1, 0));
  const float v[2] = {500.0f, 0.0f};
  CHECK_EQ(c.classify_motor(v), 0);
  CHECK(!c.keeps_draw(1, v));
  PortableRng r(59);
  int kept = 0, refused = 0;
  CHECK_EQ(disagreements(c, 0, &r, &kept, &refused) + disagreements(c, 1, &r, &kept, &refused), 0);
  // a box whose extent overflows a float: its draws are infinite or NaN
  const float m3[3 * 2] = {0.0f, 0.0f, 10.0f, 0.0f, 20.0f, 0.0f};
  const float lo3[3 * 2] = {-1.0f, -1.0f, 9.0f, -1.0f, -3e38f, -1.0f};
  const float hi3[3 * 2] = {1.0f, 1.0f, 11.0f, 1.0f, 3e38f, 1.0f};
  CHECK(c.configure(evite_test::params(8, 8), 1, 3, s, m3, lo3, hi3).ok());
  CHECK(c.is_rival(2, 0) && c.is_rival(2, 1));
  int bad = 0;
  for (int j = 0; j < 3; ++j) bad += disagreements(c, j, &r, &kept, &refused);
  CHECK_EQ(bad, 0);
}

TEST_CASE("a_loaded_table_finds_its_rivals_again") {
  PortableRng r(53);
  static C a(1), b(2);
  CHECK(configure_kind(&a, 0, 20, &r).ok());
  static std::uint8_t file[16384];
  std::size_t n = 0;
  CHECK(save_table(a, file, sizeof file, &n) == Status::Ok);
  CHECK(configure_kind(&b, 2, 7, &r).ok());  // other clusters, no rivals
  CHECK(load_table(&b, file, n).ok());
  int bad = 0, kept = 0, refused = 0;
  for (int j = 0; j < 20; ++j) {
    for (int k = 0; k < 20; ++k) CHECK_EQ(b.is_rival(j, k), a.is_rival(j, k));
    bad += disagreements(b, j, &r, &kept, &refused);
  }
  CHECK_EQ(bad, 0);
}

TEST_MAIN()
