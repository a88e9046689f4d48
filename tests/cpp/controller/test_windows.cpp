// S(i, j) windows, Q(i, j) and staying probabilities: the paper's Fig. 1
// setting by hand, and incremental values against brute-force recounts.
#include <cmath>
#include <cstdint>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;
using evite_test::configure_line;

using Small = Controller<4, 4, 8, 8>;

// Fig. 1: an 8-step trajectory with n_s = n_a = 4 (1-based as in the paper)
//   t      1 2 3 4 5 6 7 8
//   i(s_t) 1 1 2 1 3 1 2 4
//   j(a_t) 2 2 1 2 3 2 1 4
// gives Z(1,2) = {2,3,5,7}, S(1,2) = {1,2,3,2}; Z(2,1) = {4,8},
// S(2,1) = {1,4}; Z(3,3) = {6}, S(3,3) = {1}; every other list empty.
static const int kFigStates[8] = {1, 1, 2, 1, 3, 1, 2, 4};
static const int kFigActions[8] = {2, 2, 1, 2, 3, 2, 1, 4};

// c configured over 4 x 4 line clusters with windows of lam entries, then taught Fig. 1's trajectory
static void learn_fig1(Small* c, std::uint32_t lam) {
  CHECK(configure_line(c, evite_test::params(lam, 8), 4, 4) == Status::Ok);
  float s[8 * 8], a[8 * 2];
  for (int t = 0; t < 8; ++t) {
    evite_test::sensor_of(kFigStates[t] - 1, s + 8 * t);
    evite_test::motor_of(kFigActions[t] - 1, a + 2 * t);
  }
  CHECK(c->learn_trajectory(s, a, 8) == Status::Ok);
}

TEST_CASE("fig1_lists_and_entropies") {
  Small c(1);
  learn_fig1(&c, 8);
  // S(1,2) = {1,2,3,2} in time order (0-based states 0,1,2,1)
  CHECK_EQ(c.window_size(0, 1), 4);
  const int s12[4] = {0, 1, 2, 1};
  for (int k = 0; k < 4; ++k) CHECK_EQ(c.window_state(0, 1, k), s12[k]);
  CHECK_NEAR(c.q(0, 1), 1.5 * std::log(2.0), 1e-6);  // counts {1, 2, 1} of 4
  CHECK_NEAR(c.stay_probability(0, 1), 0.25, 0.0);
  // S(2,1) = {1,4}
  CHECK_EQ(c.window_size(1, 0), 2);
  CHECK_EQ(c.window_state(1, 0, 0), 0);
  CHECK_EQ(c.window_state(1, 0, 1), 3);
  CHECK_NEAR(c.q(1, 0), std::log(2.0), 1e-6);
  CHECK_EQ(c.stay_probability(1, 0), 0.0f);
  // S(3,3) = {1}: entropy 0
  CHECK_EQ(c.window_size(2, 2), 1);
  CHECK_EQ(c.q(2, 2), 0.0f);
  // every other list empty: Q = 0, stay = 0
  int non_empty = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      if (c.window_size(i, j) > 0) {
        ++non_empty;
        continue;
      }
      CHECK_EQ(c.q(i, j), 0.0f);
      CHECK_EQ(c.stay_probability(i, j), 0.0f);
    }
  CHECK_EQ(non_empty, 3);
  // 7 transitions from 8 steps; the mu-window of state 1 holds actions 2,2,2,2
  int total = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) total += c.window_size(i, j);
  CHECK_EQ(total, 7);
  CHECK_EQ(c.mu_window_size(0), 4);
  CHECK_EQ(c.mu_action_count(0, 1), 4);
}

TEST_CASE("fig1_with_window_of_three_drops_oldest") {
  Small c(1);
  learn_fig1(&c, 3);
  // S(1,2) keeps its last three entries {2,3,2}
  CHECK_EQ(c.window_size(0, 1), 3);
  CHECK_EQ(c.window_state(0, 1, 0), 1);
  CHECK_EQ(c.window_state(0, 1, 1), 2);
  CHECK_EQ(c.window_state(0, 1, 2), 1);
  const double h = -(2.0 / 3.0) * std::log(2.0 / 3.0) - (1.0 / 3.0) * std::log(1.0 / 3.0);
  CHECK_NEAR(c.q(0, 1), h, 1e-6);
  CHECK_EQ(c.stay_probability(0, 1), 0.0f);
}

TEST_CASE("trajectory_boundary_creates_no_transition") {
  Small c(1);
  learn_fig1(&c, 8);
  // a second trajectory starting in state 1: no (4, 4) -> 1 transition
  float s[2 * 8], a[2 * 2];
  evite_test::sensor_of(0, s);
  evite_test::sensor_of(1, s + 8);
  evite_test::motor_of(0, a);
  evite_test::motor_of(0, a + 2);
  CHECK(c.learn_trajectory(s, a, 2) == Status::Ok);
  CHECK_EQ(c.window_size(3, 3), 0);
  CHECK_EQ(c.window_size(0, 0), 1);
  // a step after learning records no transition from the archive either
  float motor[2] = {0.0f, 0.0f};
  Decision d;
  CHECK(c.step(s, motor, &d) == Status::Ok);
  CHECK_EQ(c.window_size(1, 0), 2);
}

TEST_CASE("nonfinite_trajectory_is_refused_whole") {
  Small c(1);
  ControllerParams p = evite_test::params(8, 8);
  CHECK(configure_line(&c, p, 4, 4) == Status::Ok);
  float s[3 * 8], a[3 * 2];
  for (int t = 0; t < 3; ++t) {
    evite_test::sensor_of(t, s + 8 * t);
    evite_test::motor_of(t, a + 2 * t);
  }
  s[2 * 8 + 5] = std::nanf("");
  CHECK(c.learn_trajectory(s, a, 3) == Status::NonFinite);
  CHECK_EQ(c.window_size(0, 0), 0);
  CHECK_EQ(c.mu_window_size(0), 0);
}

// brute force: keep the full stream per pair and recount the last lambda
template <int MaxS, int MaxA, int Lam>
static void check_against_recount(std::uint64_t seed, int n_s, int n_a, int lambda, int transitions) {
  using C = Controller<MaxS, MaxA, Lam, 4>;
  static C c(seed);
  ControllerParams p;
  p.lam = static_cast<std::uint32_t>(lambda);
  p.mu = 4;
  CHECK(configure_line(&c, p, n_s, n_a) == Status::Ok);
  static int stream[MaxS * MaxA][4096];
  static int len[MaxS * MaxA];
  for (int k = 0; k < MaxS * MaxA; ++k) len[k] = 0;
  static constexpr ClogcTable<Lam> table{};
  PortableRng r(seed ^ 0x5EEDu);
  for (int t = 0; t < transitions; ++t) {
    const int i = static_cast<int>(r.below(n_s)), j = static_cast<int>(r.below(n_a));
    // skewed next states so that entropies vary
    const int k = r.below(4) == 0 ? i : static_cast<int>(r.below(n_s));
    CHECK(c.add_transition(i, j, k) == Status::Ok);
    const int pr = i * MaxA + j;
    if (len[pr] < 4096) stream[pr][len[pr]++] = k;
  }
  int overflowing = 0;
  for (int i = 0; i < n_s; ++i)
    for (int j = 0; j < n_a; ++j) {
      const int pr = i * MaxA + j;
      const int n = len[pr] < lambda ? len[pr] : lambda;
      if (len[pr] > lambda) ++overflowing;
      int hist[MaxS] = {0};
      for (int t = len[pr] - n; t < len[pr]; ++t) ++hist[stream[pr][t]];
      std::int64_t sum = 0;
      double h = 0.0;
      for (int k = 0; k < n_s; ++k) {
        sum += table[hist[k]];
        if (hist[k] > 0) h -= (static_cast<double>(hist[k]) / n) * std::log(static_cast<double>(hist[k]) / n);
        CHECK_EQ(c.next_state_count(i, j, k), hist[k]);
      }
      CHECK_EQ(c.window_size(i, j), n);
      CHECK_EQ(c.clogc_sum(i, j), sum);
      CHECK_EQ(c.q(i, j), entropy_from_sum(table, n, sum));
      CHECK_NEAR(c.q(i, j), h, 2e-6);
      const float stay = n == 0 ? 0.0f : static_cast<float>(hist[i]) / static_cast<float>(n);
      CHECK_EQ(c.stay_probability(i, j), stay);
      // the window holds the last n entries in order
      for (int a = 0; a < n; ++a) CHECK_EQ(c.window_state(i, j, a), stream[pr][len[pr] - n + a]);
    }
  // the stream must have overflowed some windows, or the test proves less
  if (transitions > 4 * n_s * n_a * lambda) CHECK(overflowing > 0);
}

TEST_CASE("incremental_equals_recount_window_partial") { check_against_recount<6, 4, 64>(11, 6, 4, 64, 300); }
TEST_CASE("incremental_equals_recount_window_overflowing") {
  check_against_recount<6, 4, 64>(12, 6, 4, 7, 5000);
  check_against_recount<6, 4, 64>(13, 5, 3, 64, 20000);
}
TEST_CASE("incremental_equals_recount_wide_counts") {
  // lambda > 255 switches the count type to 16 bits
  check_against_recount<3, 2, 600>(14, 3, 2, 600, 20000);
}

// a configuration empties only the rows its clusters use: a controller that learned over 6 x 4 clusters, then
// over 2 x 2, then over 5 x 3 has the tables and makes the decisions of a new one over 5 x 3
TEST_CASE("reconfigured_controller_equals_a_new_one") {
  using C = Controller<6, 4, 16, 8>;
  static C used(7), fresh(7);
  PortableRng r(99);
  for (const int n : {6, 2}) {
    CHECK(configure_line(&used, evite_test::params(16, 8), n, n == 6 ? 4 : 2) == Status::Ok);
    for (int t = 0; t < 3000; ++t) {
      const int i = static_cast<int>(r.below(static_cast<std::uint32_t>(n)));
      CHECK(used.add_transition(i, static_cast<int>(r.below(n == 6 ? 4u : 2u)), static_cast<int>(r.below(static_cast<std::uint32_t>(n)))) == Status::Ok);
    }
    float s[8], m[2];
    for (int t = 0; t < 500; ++t) {
      evite_test::sensor_of(static_cast<int>(r.below(static_cast<std::uint32_t>(n))), s);
      CHECK(used.step(s, m) == Status::Ok);
    }
  }
  used.reseed(5);
  fresh.reseed(5);
  CHECK(configure_line(&used, evite_test::params(16, 8), 5, 3) == Status::Ok);
  CHECK(configure_line(&fresh, evite_test::params(16, 8), 5, 3) == Status::Ok);
  for (int i = 0; i < 5; ++i) {
    CHECK_EQ(used.mu_window_size(i), 0);
    CHECK_EQ(used.babbling(i), fresh.babbling(i));
    for (int j = 0; j < 3; ++j) {
      CHECK_EQ(used.window_size(i, j), 0);
      CHECK_EQ(used.clogc_sum(i, j), 0);
      CHECK_EQ(used.mu_action_count(i, j), 0);
      for (int k = 0; k < 5; ++k) CHECK_EQ(used.next_state_count(i, j, k), 0);
    }
  }
  float s[8], mu[2], mf[2];
  for (int t = 0; t < 4000; ++t) {
    evite_test::sensor_of(static_cast<int>(r.below(5)), s);
    Decision du, df;
    CHECK(used.step(s, mu, &du) == Status::Ok);
    CHECK(fresh.step(s, mf, &df) == Status::Ok);
    CHECK(du.action == df.action && du.mode == df.mode && du.score == df.score);
    CHECK(mu[0] == mf[0] && mu[1] == mf[1]);
  }
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 3; ++j) {
      CHECK_EQ(used.window_size(i, j), fresh.window_size(i, j));
      CHECK_EQ(used.clogc_sum(i, j), fresh.clogc_sum(i, j));
      CHECK_EQ(used.q(i, j), fresh.q(i, j));
      CHECK_EQ(used.stay_probability(i, j), fresh.stay_probability(i, j));
      for (int k = 0; k < 5; ++k) CHECK_EQ(used.next_state_count(i, j, k), fresh.next_state_count(i, j, k));
    }
}

TEST_MAIN()
