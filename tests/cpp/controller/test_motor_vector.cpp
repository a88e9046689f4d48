// The motor vector: redrawn every step, or held (action, motor vector, mode)
// while the state stays that of the previous step, with no random draw.
#include <cstdint>
#include <cstring>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;
using evite_test::configure_line;

using C = Controller<5, 4, 16, 12>;

static bool same_rng(const PortableRng& a, const PortableRng& b) {
  PortableRng x = a, y = b;
  for (int k = 0; k < 4; ++k)
    if (x.next_u32() != y.next_u32()) return false;
  return true;
}

TEST_CASE("hold_keeps_the_decision_while_the_state_stays") {
  static C c(8);
  ControllerParams p = evite_test::params(16, 12, 2);
  p.motor_vector = MotorVector::Hold;
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  PortableRng r(4);
  float s[8], m[2], prev_m[2] = {0, 0};
  Decision prev;
  bool has_prev = false;
  int held = 0, decided = 0, runs = 0;
  std::uint32_t counts[kModeCount] = {0, 0, 0};
  for (int t = 0; t < 3000; ++t) {
    // runs of one state, of random lengths
    static int state = 0, left = 0;
    if (left == 0) {
      state = static_cast<int>(r.below(5));
      left = 1 + static_cast<int>(r.below(6));
      ++runs;
    }
    --left;
    if (t % 500 == 0) c.begin_epoch();
    evite_test::sensor_of(state, s);
    const PortableRng before = c.rng();
    Decision d;
    CHECK(c.step(s, m, &d) == Status::Ok);
    const bool stays = has_prev && t % 500 != 0 && d.state == prev.state;
    CHECK_EQ(d.held, stays);
    if (stays) {
      ++held;
      CHECK_EQ(d.action, prev.action);
      CHECK(d.mode == prev.mode);
      CHECK_EQ(m[0], prev_m[0]);
      CHECK_EQ(m[1], prev_m[1]);
      CHECK_EQ(d.draws, 0);
      CHECK(same_rng(before, c.rng()));  // nothing drawn
    } else {
      ++decided;
      CHECK(!same_rng(before, c.rng()));
    }
    ++counts[static_cast<int>(d.mode)];
    prev = d;
    prev_m[0] = m[0];
    prev_m[1] = m[1];
    has_prev = true;
  }
  CHECK(held > 500 && decided > 500 && runs > 500);
  // a held step counts in the mode of the decision it holds
  for (int k = 0; k < kModeCount; ++k) CHECK_EQ(c.mode_count(static_cast<Mode>(k)), counts[k]);
  CHECK(counts[static_cast<int>(Mode::Curious)] > 0);
}

TEST_CASE("held_steps_still_record_transitions_and_visits") {
  static C c(8);
  ControllerParams p = evite_test::params(16, 12);
  p.motor_vector = MotorVector::Hold;
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  float s[8], m[2];
  evite_test::sensor_of(3, s);
  Decision d;
  for (int t = 0; t < 5; ++t) CHECK(c.step(s, m, &d) == Status::Ok);
  CHECK_EQ(c.window_size(3, d.action), 4);  // (3, j) -> 3 four times
  CHECK_EQ(c.stay_probability(3, d.action), 1.0f);
  CHECK_EQ(c.mu_window_size(3), 5);
  CHECK_EQ(c.mu_action_count(3, d.action), 5);
}

TEST_CASE("redraw_draws_a_new_vector_every_step") {
  static C c(8);
  ControllerParams p = evite_test::params(16, 12);
  CHECK(configure_line(&c, p, 5, 4) == Status::Ok);
  float s[8], m[2], prev[2] = {0, 0};
  evite_test::sensor_of(1, s);
  int same = 0;
  for (int t = 0; t < 200; ++t) {
    const PortableRng before = c.rng();
    Decision d;
    CHECK(c.step(s, m, &d) == Status::Ok);
    CHECK(!d.held);
    CHECK(!same_rng(before, c.rng()));
    same += m[0] == prev[0] && m[1] == prev[1];
    prev[0] = m[0];
    prev[1] = m[1];
  }
  CHECK(same == 0);
}

TEST_MAIN()
