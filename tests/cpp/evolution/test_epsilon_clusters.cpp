// ε-clustering on hand-made vectors, and the entropy of label streams.
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "check.hpp"
#include "evolution/epsilon_clusters.hpp"
#include "evolution/evaluation.hpp"
#include "sim/rng.hpp"

using namespace evite::evolution;

TEST_CASE("hand_made_points_found_the_expected_centres") {
  GrowingEpsilonClusters c(2, 1.0);
  const float pts[][2] = {{0, 0}, {0.5f, 0}, {3, 0}, {1.5f, 0}, {2.2f, 0}, {0, 0.9f}, {10, 10}};
  // (0,0) new 0; (0.5,0) joins 0; (3,0) new 1; (1.5,0) is 1.5 from both: new 2;
  // (2.2,0) nearest is 2 (0.7): joins 2; (0,0.9) joins 0; (10,10) new 3
  const int want[] = {0, 0, 1, 2, 2, 0, 3};
  for (int k = 0; k < 7; ++k) CHECK(c.assign(pts[k]) == want[k]);
  CHECK(c.size() == 4);
  const std::vector<float> centres = {0, 0, 3, 0, 1.5f, 0, 10, 10};
  CHECK(c.centres() == centres);
}

TEST_CASE("a_point_exactly_at_epsilon_joins") {
  GrowingEpsilonClusters c(1, 2.0);
  const float a = 0, b = 2, d = 4.5f;
  CHECK(c.assign(&a) == 0);
  CHECK(c.assign(&b) == 0);
  CHECK(c.assign(&d) == 1);
}

TEST_CASE("nearest_wins_over_oldest_within_epsilon") {
  GrowingEpsilonClusters c(1, 1.0);
  const float p0 = 0, p1 = 1.5f, x = 1.2f;
  c.assign(&p0);
  c.assign(&p1);
  CHECK(c.assign(&x) == 1);  // 1.2 is within ε of both, nearer to 1.5
}

TEST_CASE("the_hint_is_taken_only_within_a_hair_less_than_half_epsilon") {
  // ε = 2: centres at 0 and 2.00001, and x at 1.00004, just past ε/2 from the first (its square 1.00008, above the
  // shortcut's 0.9999 and below 1.0001) and nearer the second (0.99997): the hint is not taken
  GrowingEpsilonClusters c(1, 2.0);
  const float a = 0, b = 2.00001f, x = 1.00004f, y = 0.99996f;
  CHECK(c.assign(&a) == 0);
  CHECK(c.assign(&b) == 1);
  CHECK(c.assign(&x, 0) == 1);
  CHECK(c.assign(&x) == 1);
  CHECK(c.assign(&y, 0) == 0);  // within ε/2 of the hint but not a hair less (0.99992): searched, and the nearest
  CHECK(c.size() == 2);
}

TEST_CASE("hint_never_changes_the_label") {
  // a stream assigned with and without hints: same labels, same centres
  GrowingEpsilonClusters a(3, 0.8), b(3, 0.8);
  int prev = -1;
  for (int t = 0; t < 2000; ++t) {
    const float x[3] = {float(std::sin(0.013 * t) * 3), float(std::cos(0.029 * t) * 2), float(std::sin(0.005 * t))};
    const int la = a.assign(x, prev);
    const int lb = b.assign(x);
    CHECK(la == lb);
    prev = la;
  }
  CHECK(a.centres() == b.centres());
  CHECK(a.size() > 5);
}

TEST_CASE("a_hint_that_names_no_centre_is_ignored") {
  // with no centre yet, hint 0 names none: x founds centre 0; then hints past the last centre found nothing new
  GrowingEpsilonClusters c(2, 1.0);
  const float x[2] = {0, 0}, y[2] = {5, 0}, near_x[2] = {0.1f, 0};
  CHECK_EQ(c.assign(x, 0), 0);
  CHECK_EQ(c.assign(y, 1), 1);
  CHECK_EQ(c.assign(near_x, 2), 0);
  CHECK_EQ(c.assign(near_x, 7), 0);
  CHECK_EQ(c.size(), 2);
}

TEST_CASE("a_tie_within_epsilon_goes_to_the_oldest_centre") {
  // x within epsilon of two centres, at the same distance from both (1.5 apart, epsilon 1: x = 0.75 halfway; in
  // two dimensions (2, 0) and (0, 2), x = (1, 1)): the older wins, whatever the hint
  GrowingEpsilonClusters line(1, 1.0);
  const float a = 0, b = 1.5f, x = 0.75f;
  line.assign(&a);
  line.assign(&b);
  CHECK_EQ(line.assign(&x), 0);
  CHECK_EQ(line.assign(&x, 1), 0);
  GrowingEpsilonClusters plane(2, 1.5);
  const float p[2] = {2, 0}, q[2] = {0, 2}, y[2] = {1, 1};
  plane.assign(p);
  plane.assign(q);
  CHECK_EQ(plane.assign(y), 0);
  CHECK_EQ(plane.size(), 2);
}

TEST_CASE("a_point_just_within_epsilon_of_a_tree_centre_joins_it") {
  // epsilon 100, centres at 0, -300, ..., -29700 (the tree holds the first 64), and x = 99.998 past the largest: its
  // squared distance 9999.6, a hair below epsilon squared, is the root box's gap too, and the search must not
  // prune that box
  GrowingEpsilonClusters c(1, 100.0);
  for (int k = 0; k < 100; ++k) {
    const float at = -300.0f * float(k);
    CHECK_EQ(c.assign(&at), k);
  }
  const float x = 99.998f;
  CHECK_EQ(c.assign(&x), 0);
  CHECK_EQ(c.size(), 100);
}

TEST_CASE("a_tie_across_two_leaves_of_the_tree_goes_to_the_oldest_centre") {
  // epsilon 200, centres at 0, -300, ..., -59700 (the tree holds the first 192, four leaves of 48 along the line),
  // and x = -28650 halfway between centre 96, the lower half's largest, and centre 95, the upper half's smallest: the
  // lower half is searched first (its gap ties the other's) and finds 96 at 150, then the upper half's box lies
  // exactly that far, and must be searched for the older centre at the same distance
  GrowingEpsilonClusters c(1, 200.0);
  for (int k = 0; k < 200; ++k) {
    const float at = -300.0f * float(k);
    CHECK_EQ(c.assign(&at), k);
  }
  const float x = -28650.0f;
  CHECK_EQ(c.assign(&x), 95);
  CHECK_EQ(c.size(), 200);
}

TEST_CASE("in_a_leaf_a_centre_exactly_epsilon_away_joins_and_a_nearer_or_older_one_wins") {
  // epsilon 200 and 64 centres at 0, -300, ..., -18900: the tree is one leaf, scanned in creation order. x = -100 is
  // 100 from centre 0 and exactly epsilon from centre 1, scanned after it: centre 0 stays; x = 200 is exactly epsilon
  // from centre 0 and joins it; z = -150, as far from both, joins the older
  GrowingEpsilonClusters c(1, 200.0);
  for (int k = 0; k < 64; ++k) {
    const float at = -300.0f * float(k);
    CHECK_EQ(c.assign(&at), k);
  }
  const float x = -100.0f, y = 200.0f, z = -150.0f;
  CHECK_EQ(c.assign(&x), 0);
  CHECK_EQ(c.assign(&y), 0);
  CHECK_EQ(c.assign(&z), 0);
  CHECK_EQ(c.size(), 64);
}

TEST_CASE("in_a_batch_a_centre_founded_earlier_in_it_is_joined_as_assign_would") {
  // epsilon 2, one batch on no centres: 0 and 3 found centres 0 and 1; 1 is nearer 0 than 1 (exactly epsilon
  // from it); 1.5 is as near both and joins the older; 5 is exactly epsilon from centre 1 and joins it
  GrowingEpsilonClusters c(1, 2.0);
  const float xs[] = {0, 3, 1, 1.5f, 5};
  int32_t labels[5];
  c.assign_batch(xs, 5, labels, 1);
  const int32_t want[] = {0, 1, 0, 0, 1};
  for (int k = 0; k < 5; ++k) CHECK_EQ(labels[k], want[k]);
  CHECK_EQ(c.size(), 2);
}

// the oracle: a full scan over the centres in creation order (a centre's sum stops once past the best so far: the
// terms are squares, so a sum never decreases, and that centre could not have been kept)
struct BruteForce {
  int dim;
  double eps;
  std::vector<float> centres;
  int assign(const float* x) {
    const int n = int(centres.size()) / dim;
    int best = -1;
    float best_d = 0;
    for (int c = 0; c < n; ++c) {
      float d = 0;
      int k = 0;
      for (; k < dim && !(best >= 0 && d > best_d); ++k) {
        const float e = x[k] - centres[size_t(c) * dim + k];
        d += e * e;
      }
      if (k < dim) continue;
      if (best < 0 || d < best_d) {
        best = c;
        best_d = d;
      }
    }
    if (best >= 0 && best_d <= float(eps * eps)) return best;
    centres.insert(centres.end(), x, x + dim);
    return n;
  }
};

TEST_CASE("grid_search_gives_the_labels_of_a_full_scan") {
  // IR-like 8-d vectors: ambient on most sensors, a few near a wall, with noise,
  // some on the grid's cell borders (multiples of 2ε = 900) and some negative
  for (const double eps : {450.0, 100.0, 37.5}) {
    GrowingEpsilonClusters fast(8, eps);
    BruteForce slow{8, eps, {}};
    evite::sim::WorldRng rng(17);
    int prev = -1;
    for (int t = 0; t < 1500; ++t) {
      float x[8];
      for (int k = 0; k < 8; ++k) {
        const double u = rng.uniform();
        x[k] = float(u < 0.6 ? 67.0 + 3.0 * rng.normal() : (u < 0.8 ? 4095.0 * rng.uniform() : 900.0 * int(5 * rng.uniform()) - 450.0 + 2 * rng.normal()));
      }
      const int a = fast.assign(x, prev);
      const int b = slow.assign(x);
      if (t == 750) {
        // a batch in the middle of the stream, then one-by-one again
        std::vector<float> batch(200 * 8);
        std::vector<int32_t> got(200);
        for (size_t i = 0; i < batch.size(); ++i) batch[i] = float(4095 * rng.uniform());
        fast.assign_batch(batch.data(), 200, got.data(), 2);
        for (int i = 0; i < 200; ++i) CHECK(got[i] == slow.assign(&batch[size_t(i) * 8]));
      }
      CHECK(a == b);
      if (a != b) return;
      prev = a;
    }
    CHECK(fast.centres() == slow.centres);
    CHECK(fast.size() > 1000);  // a tree of many leaves of 64
  }
}

TEST_CASE("both_vector_kernels_and_any_dimension_give_the_labels_of_a_full_scan") {
  // the leaves' lanes and the 8-d box gaps in AVX2 and in SSE2, and a 2-d and a 5-d stream (scalar box gaps,
  // leaves with padding lanes), each against the full scan
  for (const bool avx2 : {true, false}) {
    GrowingEpsilonClusters::allow_avx2(avx2);
    for (const int dim : {8, 2, 5}) {
      const double eps = dim == 2 ? 150.0 : 450.0;
      GrowingEpsilonClusters fast(dim, eps);
      BruteForce slow{dim, eps, {}};
      evite::sim::WorldRng rng(41 + dim);
      // (more than 1024 vectors a batch, so that two threads share it)
      std::vector<float> batch(1100 * size_t(dim));
      std::vector<int32_t> got(1100);
      for (int part = 0; part < 3; ++part) {
        for (float& v : batch) v = float(rng.uniform() < 0.5 ? 67 + 30 * rng.normal() : 4095 * rng.uniform());
        fast.assign_batch(batch.data(), 1100, got.data(), 2);
        for (int t = 0; t < 1100; ++t) {
          const int want = slow.assign(&batch[size_t(t) * size_t(dim)]);
          CHECK(got[size_t(t)] == want);
          if (got[size_t(t)] != want) {
            GrowingEpsilonClusters::allow_avx2(true);
            return;
          }
        }
      }
      CHECK(fast.centres() == slow.centres);
      CHECK(fast.size() > 256);  // more than four leaves of 64
    }
  }
  GrowingEpsilonClusters::allow_avx2(true);
}

TEST_CASE("a_one_dimensional_stream_grows_a_tree_with_the_labels_of_a_full_scan") {
  // one dimension, the split axis chosen among one: hundreds of centres, so that the tree splits, one by one and
  // in batches, against the full scan
  GrowingEpsilonClusters fast(1, 4.0);
  BruteForce slow{1, 4.0, {}};
  evite::sim::WorldRng rng(43);
  std::vector<float> batch(1100);
  std::vector<int32_t> got(1100);
  int wrong = 0;
  for (int part = 0; part < 3; ++part) {
    for (float& v : batch) v = float(4095 * rng.uniform());
    if (part == 1) {
      for (int t = 0; t < 1100; ++t) wrong += fast.assign(&batch[size_t(t)]) != slow.assign(&batch[size_t(t)]);
      continue;
    }
    fast.assign_batch(batch.data(), 1100, got.data(), 1);
    for (int t = 0; t < 1100; ++t) wrong += got[size_t(t)] != slow.assign(&batch[size_t(t)]);
  }
  CHECK_EQ(wrong, 0);
  CHECK(fast.centres() == slow.centres);
  CHECK(fast.size() > 256);  // more than four leaves of 64
}

TEST_CASE("nearest_ties_go_to_the_oldest_centre") {
  // x halfway between two centres, in one and in two dimensions: the full scan keeps the older
  GrowingEpsilonClusters line(1, 1.0);
  const float a = 0, b = 3, x = 1.5f;
  line.assign(&a);
  line.assign(&b);
  float d = -1;
  CHECK_EQ(line.nearest(&x, &d), 0);
  CHECK(d == 2.25f);
  GrowingEpsilonClusters plane(2, 1.0);
  const float p[3][2] = {{4, 0}, {0, 4}, {0, 0}}, y[2] = {2, 2};
  for (const auto& q : p) plane.assign(q);
  CHECK_EQ(plane.nearest(y), 0);  // 8 from each of the three
}

TEST_CASE("batch_assignment_equals_one_by_one_whatever_the_threads") {
  // a first batch from scratch, then batches against a grown tree, on 1 and 3 threads
  // (a batch of more than 2048 vectors, so that three threads share it)
  constexpr int kPart = 2100;
  evite::sim::WorldRng rng(5);
  std::vector<float> xs(3 * kPart * 8);
  for (size_t i = 0; i < xs.size(); ++i) xs[i] = float(rng.uniform() < 0.5 ? 67 + 3 * rng.normal() : 4095 * rng.uniform());
  GrowingEpsilonClusters one(8, 450), b1(8, 450), b3(8, 450);
  std::vector<int32_t> want(3 * kPart), l1(kPart), l3(kPart);
  for (int i = 0; i < 3 * kPart; ++i) want[i] = one.assign(&xs[size_t(i) * 8]);
  for (int part = 0; part < 3; ++part) {
    b1.assign_batch(&xs[size_t(part) * kPart * 8], kPart, l1.data(), 1);
    b3.assign_batch(&xs[size_t(part) * kPart * 8], kPart, l3.data(), 3);
    CHECK(std::equal(l1.begin(), l1.end(), want.begin() + part * kPart));
    CHECK(l1 == l3);
  }
  CHECK(one.centres() == b1.centres() && b1.centres() == b3.centres());
  CHECK(one.size() > 2000);
}

TEST_CASE("batches_of_trajectories_give_the_labels_of_a_full_scan") {
  // random walks in 8-d, as a robot's readings drift from step to step: most vectors lie within ε/2 of the
  // previous one's centre (the batch's shortcut), the others cross to a neighbour or found a centre
  for (const double eps : {450.0, 150.0}) {
    GrowingEpsilonClusters fast(8, eps);
    BruteForce slow{8, eps, {}};
    evite::sim::WorldRng rng(23);
    float x[8];
    for (float& v : x) v = float(4095 * rng.uniform());
    for (int part = 0; part < 6; ++part) {
      std::vector<float> batch(1100 * 8);  // more than 1024: two threads share the odd parts
      for (int t = 0; t < 1100; ++t)
        for (int k = 0; k < 8; ++k) {
          x[k] = float(std::fmin(4095.0, std::fmax(0.0, x[k] + (rng.uniform() < 0.02 ? 600.0 : 25.0) * rng.normal())));
          batch[size_t(t) * 8 + size_t(k)] = x[k];
        }
      std::vector<int32_t> got(1100);
      fast.assign_batch(batch.data(), 1100, got.data(), part % 2 ? 2 : 1);
      for (int t = 0; t < 1100; ++t) {
        const int want = slow.assign(&batch[size_t(t) * 8]);
        CHECK(got[size_t(t)] == want);
        if (got[size_t(t)] != want) return;
      }
    }
    CHECK(fast.centres() == slow.centres);
    CHECK(fast.size() > 256);
  }
}

TEST_CASE("centres_lie_more_than_epsilon_apart") {
  GrowingEpsilonClusters c(2, 0.5);
  for (int t = 0; t < 500; ++t) {
    const float x[2] = {float(std::fmod(t * 0.37, 4.0)), float(std::fmod(t * 0.91, 3.0))};
    c.assign(x);
  }
  const auto& m = c.centres();
  for (int i = 0; i < c.size(); ++i)
    for (int j = 0; j < i; ++j) CHECK(std::hypot(m[2 * i] - m[2 * j], m[2 * i + 1] - m[2 * j + 1]) > 0.5);
}

TEST_CASE("restoring_a_centre_within_epsilon_is_refused") {
  GrowingEpsilonClusters c(1, 1.0);
  const float a = 0, b = 0.5f;
  c.add_centre(&a);
  CHECK_THROWS_WITH(c.add_centre(&b), "within epsilon");
  const float at_epsilon = 1.0f, inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  CHECK_THROWS_WITH(c.add_centre(&at_epsilon), "within epsilon");  // exactly epsilon away: assign() would join it
  CHECK_THROWS_WITH(c.add_centre(&inf), "not finite");
  CHECK_THROWS_WITH(c.add_centre(&nan), "not finite");
  CHECK_EQ(c.size(), 1);
  CHECK_THROWS_WITH(GrowingEpsilonClusters(0, 1.0), "dim must be >= 1");
  CHECK_THROWS_WITH(GrowingEpsilonClusters(2, 0.0), "epsilon must be > 0");
}

TEST_CASE("constant_stream_has_zero_entropy") {
  std::vector<int32_t> s(1000, 3), a(1000, 7);
  CHECK(sensorimotor_entropy(s.data(), a.data(), 1000) == 0.0);
}

TEST_CASE("even_spread_over_k_states_has_entropy_ln_k") {
  const int k = 6, n = 600;
  std::vector<int32_t> s(n), a(n);
  for (int t = 0; t < n; ++t) {
    s[t] = (t % k) / 2;  // 3 sensor clusters × 2 motor clusters = 6 states
    a[t] = (t % k) % 2;
  }
  CHECK_NEAR(sensorimotor_entropy(s.data(), a.data(), n), std::log(double(k)), 1e-12);
}

TEST_CASE("entropy_matches_counts_for_an_uneven_stream") {
  // states with counts 1, 2, 3: H = -sum (c/6) ln(c/6)
  const int32_t s[] = {0, 1, 1, 2, 2, 2};
  const int32_t a[] = {0, 0, 0, 0, 0, 0};
  const double want = -(1 / 6.0 * std::log(1 / 6.0) + 2 / 6.0 * std::log(2 / 6.0) + 3 / 6.0 * std::log(3 / 6.0));
  CHECK_NEAR(sensorimotor_entropy(s, a, 6), want, 1e-12);
}

TEST_MAIN()
