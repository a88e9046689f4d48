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
// and huge coordinates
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
        default:
          centre = (r->below(2) == 0 ? 1e-20f : 3e4f) * (r->uniform01() - 0.5f);
          below = centre * centre * r->uniform01() + 1e-25f;
          above = 1e-3f * r->uniform01();
          break;
      }
      m[2 * j + d] = centre;
      lo[2 * j + d] = centre - below;
      hi[2 * j + d] = centre + above;
    }
  ControllerParams p = evite_test::params(8, 8);
  return c->configure(p, 2, n_a, s, m, lo, hi);
}

// points of cluster j's box: its corners, edge midpoints, a lattice of sixteenths, and draws as a step makes them
// (lo + u (hi - lo), u on the grid k 2^-24, its extremes included); returns how many disagreed with a full scan
static int disagreements(const C& c, int j, PortableRng* r, int* kept, int* refused) {
  const float* lo = c.box_lo(j);
  const float* hi = c.box_hi(j);
  int bad = 0;
  auto check = [&](const float v[2]) {
    const bool keep = c.keeps_draw(j, v);
    bad += keep != (c.classify_motor(v) == j);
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
  for (int kind = 0; kind < 4; ++kind)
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
