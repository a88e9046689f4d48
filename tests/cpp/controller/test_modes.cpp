// Mode selection: babbling exactly while every |Z(i, j)| is below the
// threshold; then curious about 95 % and exploratory about 5 % of steps,
// each choosing as its rule says.
#include <cmath>
#include <cstdint>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;
using evite_test::configure_line;

using C = Controller<5, 4, 16, 12>;

TEST_CASE("babbling_exactly_while_all_windows_below_threshold") {
  static C c(21);
  ControllerParams p = evite_test::params(16, 12, 6);
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  PortableRng r(99);
  float s[8], m[2] = {0.0f, 0.0f};
  int babbling = 0, other = 0;
  for (int t = 0; t < 4000; ++t) {
    evite_test::sensor_of(static_cast<int>(r.below(5)), s);
    Decision d;
    CHECK(c.step(s, m, &d) == Status::Ok);
    bool all_below = true;
    for (int j = 0; j < 4; ++j) all_below = all_below && c.window_size(d.state, j) < 6;
    CHECK_EQ(d.mode == Mode::Babbling, all_below);
    CHECK_EQ(c.babbling(d.state), all_below);
    (d.mode == Mode::Babbling ? babbling : other)++;
  }
  // both regimes occurred
  CHECK(babbling > 20);
  CHECK(other > 1000);
  CHECK_EQ(c.mode_count(Mode::Babbling), static_cast<std::uint32_t>(babbling));
}

TEST_CASE("default_threshold_is_lambda") {
  static C c(3);
  ControllerParams p = evite_test::params(9, 12);
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  CHECK_EQ(c.params().babble_threshold, 9u);
  for (int k = 0; k < 8; ++k) CHECK(c.add_transition(2, 1, 0) == Status::Ok);
  CHECK(c.babbling(2));
  CHECK(c.add_transition(2, 1, 0) == Status::Ok);
  CHECK(!c.babbling(2));
  p.babble_threshold = 10;  // above lambda: the state could never leave babbling
  CHECK(configure_line(&c, p, 5, 4) == Status::BadParameter);
}

TEST_CASE("curious_and_exploratory_frequencies_and_rules") {
  static C c(5);
  ControllerParams p = evite_test::params(16, 12, 1);
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  // one transition per (i, 0) leaves babbling everywhere
  for (int i = 0; i < 5; ++i) CHECK(c.add_transition(i, 0, (i + 1) % 5) == Status::Ok);
  PortableRng r(77);
  float s[8], m[2] = {0.0f, 0.0f};
  long curious = 0, exploratory = 0;
  const long steps = 100000;
  for (long t = 0; t < steps; ++t) {
    const int want = static_cast<int>(r.below(5));
    evite_test::sensor_of(want, s);
    // mu counts at decision time: step records a transition first, which leaves mu untouched
    int mu_before[4];
    for (int j = 0; j < 4; ++j) mu_before[j] = c.mu_action_count(want, j);
    Decision d;
    CHECK(c.step(s, m, &d) == Status::Ok);
    CHECK_EQ(d.state, want);
    if (d.mode == Mode::Curious) {
      ++curious;
      float best = c.score(d.state, 0);
      for (int j = 1; j < 4; ++j) best = c.score(d.state, j) > best ? c.score(d.state, j) : best;
      CHECK_EQ(c.score(d.state, d.action), best);
      CHECK_EQ(d.score, best);
    } else if (d.mode == Mode::Exploratory) {
      ++exploratory;
      int least = mu_before[0];
      for (int j = 1; j < 4; ++j) least = mu_before[j] < least ? mu_before[j] : least;
      CHECK_EQ(mu_before[d.action], least);
    } else {
      CHECK(false);  // no babbling once every state has a full window
    }
  }
  const double fc = static_cast<double>(curious) / steps;
  CHECK_NEAR(fc, 0.95, 0.005);
  CHECK_NEAR(static_cast<double>(exploratory) / steps, 0.05, 0.005);
  CHECK_EQ(c.mode_count(Mode::Curious), static_cast<std::uint32_t>(curious));
  CHECK_EQ(c.mode_count(Mode::Exploratory), static_cast<std::uint32_t>(exploratory));
}

TEST_CASE("curious_ties_are_broken_at_random") {
  static C c(8);
  ControllerParams p = evite_test::params(16, 12, 1);
  p.curious_probability = 1.0f;
  p.alpha = 1.0f;  // score = 1 - stay: actions 1, 2, 3 tie at 1, action 0 stays
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  CHECK(c.add_transition(0, 0, 0) == Status::Ok);
  float s[8], m[2] = {0.0f, 0.0f};
  evite_test::sensor_of(0, s);
  int hist[4] = {0, 0, 0, 0};
  for (int t = 0; t < 3000; ++t) {
    c.begin_epoch();  // no transitions recorded: scores stay fixed
    Decision d;
    CHECK(c.step(s, m, &d) == Status::Ok);
    CHECK(d.mode == Mode::Curious);
    ++hist[d.action];
  }
  CHECK_EQ(hist[0], 0);
  for (int j = 1; j < 4; ++j) CHECK(hist[j] > 850 && hist[j] < 1150);
}

TEST_CASE("step_refuses_bad_input_and_unconfigured") {
  static C c(1);
  float s[8] = {0}, m[2] = {0.0f, 0.0f};
  CHECK(c.step(s, m, nullptr) == Status::NotConfigured);
  ControllerParams p = evite_test::params(16, 12);
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  s[4] = 1.0f / 0.0f;
  CHECK(c.step(s, m, nullptr) == Status::NonFinite);
  CHECK_EQ(c.steps(), 0u);
  // capacities
  CHECK(configure_line(&c, p, 6, 4) == Status::CapacityExceeded);
  p.lam = 17;
  CHECK(configure_line(&c, p, 5, 4) == Status::CapacityExceeded);
  p.lam = 16;
  p.alpha = 1.5f;
  CHECK(configure_line(&c, p, 5, 4) == Status::BadParameter);
}

TEST_CASE("same_seed_same_decisions") {
  static C a(1234), b(1234);
  ControllerParams p = evite_test::params(16, 12, 3);
  CHECK(configure_line(&a, p, 5, 4) == Status::Ok);
  CHECK(configure_line(&b, p, 5, 4) == Status::Ok);
  PortableRng r(5);
  float s[8], ma[2] = {0.0f, 0.0f}, mb[2] = {0.0f, 0.0f};
  for (int t = 0; t < 2000; ++t) {
    evite_test::sensor_of(static_cast<int>(r.below(5)), s);
    Decision da, db;
    CHECK(a.step(s, ma, &da) == Status::Ok);
    CHECK(b.step(s, mb, &db) == Status::Ok);
    CHECK(da.action == db.action && da.mode == db.mode && ma[0] == mb[0] && ma[1] == mb[1]);
  }
}

TEST_CASE("a_draw_equal_to_the_curious_probability_is_exploratory") {
  // the curious mode takes the draws strictly below curious_probability: set it to the very draw the step makes
  const std::uint64_t seed = 4242;
  PortableRng mirror(seed);
  const float u = mirror.uniform01();
  const float u2 = mirror.uniform01();
  CHECK(u > 0.0f && u < 1.0f);
  static C c(1);
  ControllerParams p = evite_test::params(16, 12, 1);
  p.curious_probability = u;
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  for (int i = 0; i < 5; ++i) CHECK(c.add_transition(i, 0, (i + 1) % 5) == Status::Ok);
  CHECK(!c.babbling(2));
  c.reseed(seed);  // the step's mode draw is the stream's first output
  float s[8], m[2] = {0.0f, 0.0f};
  evite_test::sensor_of(2, s);
  Decision d;
  CHECK(c.step(s, m, &d) == Status::Ok);
  CHECK(d.mode == Mode::Exploratory);
  // and a draw below it is curious: the probability one hair above the draw
  PortableRng again(seed);
  const float first = again.uniform01();
  CHECK(first == u && u2 != u);
  p.curious_probability = std::nextafter(u, 1.0f);
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  for (int i = 0; i < 5; ++i) CHECK(c.add_transition(i, 0, (i + 1) % 5) == Status::Ok);
  c.reseed(seed);
  CHECK(c.step(s, m, &d) == Status::Ok);
  CHECK(d.mode == Mode::Curious);
}

TEST_CASE("a_held_decision_writes_the_previous_motor_vector_into_a_fresh_buffer") {
  static C c(77);
  ControllerParams p = evite_test::params(16, 12, 1);
  p.motor_vector = MotorVector::Hold;
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  float s[8];
  evite_test::sensor_of(1, s);
  float first[2] = {0.0f, 0.0f};
  Decision d;
  CHECK(c.step(s, first, &d) == Status::Ok);
  CHECK(!d.held);
  for (int t = 0; t < 5; ++t) {
    float fresh[2] = {-12345.0f, 6789.0f};  // nothing of the step before in it
    CHECK(c.step(s, fresh, &d) == Status::Ok);
    CHECK(d.held);
    CHECK(fresh[0] == first[0] && fresh[1] == first[1]);
  }
}

TEST_CASE("step_refuses_a_null_reading_or_a_null_motor_buffer_and_counts_every_step_it_takes") {
  static C c(6);
  ControllerParams p = evite_test::params(16, 12, 3);
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  float s[8], m[2] = {0.0f, 0.0f};
  evite_test::sensor_of(0, s);
  CHECK(c.step(nullptr, m, nullptr) == Status::BadParameter);
  CHECK(c.step(s, nullptr, nullptr) == Status::BadParameter);
  CHECK(c.steps() == 0u);
  PortableRng r(3);
  for (int t = 1; t <= 300; ++t) {
    evite_test::sensor_of(static_cast<int>(r.below(5)), s);
    CHECK(c.step(s, m, nullptr) == Status::Ok);
    CHECK(c.steps() == static_cast<std::uint64_t>(t));
  }
  CHECK(c.mode_count(Mode::Babbling) + c.mode_count(Mode::Curious) + c.mode_count(Mode::Exploratory) == 300u);
}

TEST_MAIN()
