// Motor sampling: every drawn vector lies in its cluster's box and has
// that cluster's centre as nearest; after the tries, the centre.
#include <cstdint>

#include "check.hpp"
#include "fixtures.hpp"
#include "evite/controller/controller.hpp"

using namespace evite::ctl;

using C = Controller<2, 4, 8, 8>;

// four motor clusters whose boxes overlap: draws in the overlap get rejected
static Status configure_overlapping(C* c, std::uint32_t tries) {
  const float s[2 * 8] = {0, 0, 0, 0, 0, 0, 0, 0, 1000, 0, 0, 0, 0, 0, 0, 0};
  const float m[4 * 2] = {-500, -500, 500, -500, -500, 500, 500, 500};
  const float lo[4 * 2] = {-1000, -1000, -200, -1000, -1000, -200, -200, -200};
  const float hi[4 * 2] = {200, 200, 1000, 200, 200, 1000, 1000, 1000};
  ControllerParams p = evite_test::params(8, 8);
  p.sample_tries = tries;
  return c->configure(p, 2, 4, s, m, lo, hi).status;
}

TEST_CASE("every_drawn_motor_vector_lies_in_its_cluster") {
  static C c(31);
  CHECK(configure_overlapping(&c, 16) == Status::Ok);
  const float s[8] = {10, 0, 0, 0, 0, 0, 0, 0};
  float m[2] = {0.0f, 0.0f};
  int rejected_some = 0, per_action[4] = {0, 0, 0, 0};
  for (int t = 0; t < 20000; ++t) {
    Decision d;
    CHECK(c.step(s, m, &d) == Status::Ok);
    CHECK_EQ(c.classify_motor(m), d.action);
    for (int k = 0; k < 2; ++k) CHECK(m[k] >= c.box_lo(d.action)[k] && m[k] <= c.box_hi(d.action)[k]);
    CHECK(!d.used_centre);
    if (d.draws > 1) ++rejected_some;
    ++per_action[d.action];
  }
  // the overlap (a 400 x 1200 strip of each 1200 x 1200 box) gets hit
  CHECK(rejected_some > 1000);
  for (int j = 0; j < 4; ++j) CHECK(per_action[j] > 4000);
}

TEST_CASE("zero_tries_gives_the_centre") {
  static C c(32);
  CHECK(configure_overlapping(&c, 0) == Status::Ok);
  const float s[8] = {10, 0, 0, 0, 0, 0, 0, 0};
  float m[2] = {0.0f, 0.0f};
  for (int t = 0; t < 100; ++t) {
    Decision d;
    CHECK(c.step(s, m, &d) == Status::Ok);
    CHECK(d.used_centre);
    CHECK_EQ(m[0], c.motor_centre(d.action)[0]);
    CHECK_EQ(m[1], c.motor_centre(d.action)[1]);
  }
}

TEST_CASE("box_with_lo_above_hi_is_refused") {
  static C c(33);
  const float s[8] = {0};
  const float m[2] = {0, 0}, lo[2] = {1, 0}, hi[2] = {0, 0};
  CHECK(c.configure(ControllerParams{8, 8}, 1, 1, s, m, lo, hi) == Status::BadParameter);
}

TEST_MAIN()
