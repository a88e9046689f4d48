// The babbling test of each kind, against a brute-force recomputation over
// every action's window after each transition of random streams.
#include <cstdint>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;
using evite_test::configure_line;

using C = Controller<6, 5, 12, 8>;

// the paper's test and its two variants, from the window sizes alone
static bool brute_babbling(const C& c, int i, BabbleTest test, std::uint32_t threshold) {
  int untried = 0, below = 0;
  std::uint64_t sum = 0;
  for (int j = 0; j < c.n_action_clusters(); ++j) {
    const int n = c.window_size(i, j);
    untried += n == 0;
    below += static_cast<std::uint32_t>(n) < threshold;
    sum += static_cast<std::uint64_t>(n);
  }
  switch (test) {
    case BabbleTest::SomeUntried: return untried > 0;
    case BabbleTest::SumBelow: return sum < threshold;
    case BabbleTest::AllBelow: break;
  }
  return below == c.n_action_clusters();
}

static void check_stream(BabbleTest test, std::uint32_t threshold, std::uint64_t seed) {
  static C c(seed);
  ControllerParams p = evite_test::params(12, 8);
  p.babble_test = test;
  p.babble_threshold = threshold;
  CHECK(configure_line(&c, p, 6, 5) == Status::Ok);
  const std::uint32_t t = c.params().babble_threshold;  // 0 resolved to lambda
  PortableRng r(seed * 31 + 1);
  int changes = 0;
  bool was[6];
  for (int i = 0; i < 6; ++i) was[i] = c.babbling(i);
  for (int step = 0; step < 3000; ++step) {
    // states 0-2 often, 3-5 rarely, actions skewed: every regime occurs
    const int i = r.uniform01() < 0.9f ? static_cast<int>(r.below(3)) : 3 + static_cast<int>(r.below(3));
    const int j = r.uniform01() < 0.7f ? static_cast<int>(r.below(2)) : static_cast<int>(r.below(5));
    if (r.uniform01() < 0.5f) {
      CHECK(c.add_transition(i, j, static_cast<int>(r.below(6))) == Status::Ok);
    } else {
      float s[8], m[2];
      evite_test::sensor_of(i, s);
      Decision d;
      CHECK(c.step(s, m, &d) == Status::Ok);
      CHECK_EQ(d.mode == Mode::Babbling, brute_babbling(c, d.state, test, t));
    }
    for (int k = 0; k < 6; ++k) {
      const bool b = c.babbling(k);
      CHECK_EQ(b, brute_babbling(c, k, test, t));
      changes += b != was[k];
      was[k] = b;
    }
  }
  CHECK(changes >= 3);  // states did leave babbling during the stream
}

TEST_CASE("each_babbling_test_matches_brute_force_over_random_streams") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    check_stream(BabbleTest::AllBelow, 0, seed);
    check_stream(BabbleTest::AllBelow, 4, seed);
    check_stream(BabbleTest::SomeUntried, 0, seed);
    check_stream(BabbleTest::SumBelow, 0, seed);
    check_stream(BabbleTest::SumBelow, 30, seed);
  }
}

TEST_CASE("the_three_tests_differ_on_one_state") {
  static C c(1);
  ControllerParams p = evite_test::params(4, 8);
  // state 0: action 0 tried 4 times (its window full), the others never
  for (int kind = 0; kind < kBabbleTestCount; ++kind) {
    p.babble_test = static_cast<BabbleTest>(kind);
    CHECK(configure_line(&c, p, 6, 5) == Status::Ok);
    for (int n = 0; n < 4; ++n) CHECK(c.add_transition(0, 0, 1) == Status::Ok);
    // all_below: one window reached lambda; some_untried: four actions untried; sum_below: 4 >= lambda
    const bool expect = p.babble_test == BabbleTest::SomeUntried;
    CHECK_EQ(c.babbling(0), expect);
  }
}

TEST_CASE("threshold_ranges_follow_the_test") {
  static C c(1);
  ControllerParams p = evite_test::params(12, 8);
  p.babble_test = BabbleTest::SumBelow;
  p.babble_threshold = 12 * 5;  // lambda * compiled MaxA
  CHECK(configure_line(&c, p, 6, 5) == Status::Ok);
  p.babble_threshold = 12 * 5 + 1;
  CHECK(configure_line(&c, p, 6, 5) == Status::BadParameter);
  p.babble_test = BabbleTest::AllBelow;
  p.babble_threshold = 13;
  CHECK(configure_line(&c, p, 6, 5) == Status::BadParameter);
}

TEST_MAIN()
