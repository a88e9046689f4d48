// The curious mode reads each pair's score from a per-pair cache: after every
// kind of change (transitions past the window's wrap-around at lambda, steps,
// learnt trajectories, a table file loaded, new parameters) the cached float
// must be, bit for bit, the score recomputed here from the window's entries.
#include <cstdint>
#include <cstring>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/entropy.hpp"
#include "evite/controller/table_file.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;
using evite_test::configure_line;

using C = Controller<6, 4, 7, 5>;

static std::uint32_t bits(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// (1 - alpha) Q(i, j) + alpha (1 - Pr(stay | i, j)) from a recount of S(i, j)'s entries (window_state), with the
// controller's float operations in the controller's order
template <class Ctl>
static float score_from_window(const Ctl& c, int i, int j) {
  static constexpr ClogcTable<Ctl::kLambda> table{};
  const int n = c.window_size(i, j);
  int count[Ctl::kMaxSensorClusters] = {};
  for (int age = 0; age < n; ++age) ++count[c.window_state(i, j, age)];
  std::int64_t sum = 0;
  for (int k = 0; k < c.n_sensor_clusters(); ++k) sum += table[count[k]];
  const float q = entropy_from_sum(table, n, sum);
  const float stay = n == 0 ? 0.0f : static_cast<float>(count[i]) / static_cast<float>(n);
  const float alpha = c.params().alpha;
  const float one_minus_alpha = 1.0f - alpha;
  return one_minus_alpha * q + alpha * (1.0f - stay);
}

// every pair's cached score is the recomputed one and score(i, j), bit for bit; returns the pairs checked
template <class Ctl>
static int check_every_pair(const Ctl& c) {
  int checked = 0;
  for (int i = 0; i < c.n_sensor_clusters(); ++i)
    for (int j = 0; j < c.n_action_clusters(); ++j) {
      const float want = score_from_window(c, i, j);
      CHECK_EQ(bits(c.cached_score(i, j)), bits(want));
      CHECK_EQ(bits(c.score(i, j)), bits(want));
      ++checked;
    }
  return checked;
}

static ControllerParams params_with(float alpha, std::uint32_t lam) {
  ControllerParams p = evite_test::params(lam, 5, 1);
  p.alpha = alpha;
  return p;
}

TEST_CASE("cached_scores_follow_long_random_transitions_past_the_wrap_around") {
  const float alphas[] = {0.0f, 0.3f, 0.5f, 0.77f, 1.0f};
  const std::uint32_t lams[] = {1, 3, 7};
  for (float alpha : alphas)
    for (std::uint32_t lam : lams) {
      C c(11);
      CHECK(configure_line(&c, params_with(alpha, lam), 6, 4) == Status::Ok);
      CHECK_EQ(check_every_pair(c), 24);  // empty windows
      PortableRng r(static_cast<std::uint64_t>(lam) * 1000u + bits(alpha));
      for (int t = 1; t <= 20000; ++t) {
        // few states, so that windows hold repeats, the current state itself, and wrap many times
        const int i = static_cast<int>(r.below(6)), j = static_cast<int>(r.below(4));
        const int k = r.below(3) == 0 ? i : static_cast<int>(r.below(6));
        CHECK(c.add_transition(i, j, k) == Status::Ok);
        if (t % 997 == 0) check_every_pair(c);
      }
      CHECK_EQ(c.window_size(0, 0), static_cast<int>(lam));
      check_every_pair(c);
    }
}

TEST_CASE("cached_scores_follow_steps_and_learnt_trajectories") {
  C c(5);
  CHECK(configure_line(&c, params_with(0.4f, 7), 5, 3) == Status::Ok);
  PortableRng r(9);
  float s[8], m[2];
  float traj_s[40 * 8], traj_m[40 * 2];
  for (int round = 0; round < 50; ++round) {
    for (int t = 0; t < 40; ++t) {
      evite_test::sensor_of(static_cast<int>(r.below(5)), traj_s + 8 * t);
      evite_test::motor_of(static_cast<int>(r.below(3)), traj_m + 2 * t);
    }
    CHECK(c.learn_trajectory(traj_s, traj_m, 40) == Status::Ok);
    for (int t = 0; t < 100; ++t) {
      evite_test::sensor_of(static_cast<int>(r.below(5)), s);
      CHECK(c.step(s, m, nullptr) == Status::Ok);
    }
    check_every_pair(c);
  }
  CHECK(c.mode_count(Mode::Curious) > 0u);
}

TEST_CASE("cached_scores_after_a_table_file_is_loaded_and_after_new_parameters") {
  C a(3);
  CHECK(configure_line(&a, params_with(0.25f, 7), 6, 4) == Status::Ok);
  PortableRng r(4);
  for (int t = 0; t < 3000; ++t) {
    const int i = static_cast<int>(r.below(6));
    CHECK(a.add_transition(i, static_cast<int>(r.below(4)), r.below(2) == 0 ? i : static_cast<int>(r.below(6))) ==
          Status::Ok);
  }
  static std::uint8_t file[8192];
  std::size_t n = 0;
  CHECK(save_table(a, file, sizeof file, &n) == Status::Ok);
  // loaded over a controller that held other windows under another alpha
  C b(8);
  CHECK(configure_line(&b, params_with(0.9f, 3), 6, 4) == Status::Ok);
  for (int t = 0; t < 500; ++t) CHECK(b.add_transition(t % 6, t % 4, (t * 7) % 6) == Status::Ok);
  CHECK(load_table(&b, file, n).ok());
  CHECK_EQ(check_every_pair(b), 24);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j) CHECK_EQ(bits(b.cached_score(i, j)), bits(a.cached_score(i, j)));
  // configure again: empty windows under the new alpha
  CHECK(configure_line(&b, params_with(0.6f, 7), 6, 4) == Status::Ok);
  CHECK_EQ(check_every_pair(b), 24);
  CHECK_EQ(bits(b.cached_score(5, 3)), bits(0.6f));
}

TEST_CASE("cached_scores_of_a_robot_sized_build_with_full_windows_wrapped") {
  // the robot-sized capacities with the paper's lambda: every window full, then one more pass that wraps each
  using E = Controller<24, 12, 500, 60>;
  static E e(1);
  ControllerParams p;
  CHECK(configure_line(&e, p, 24, 12) == Status::Ok);
  PortableRng r(21);
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < 24; ++i)
      for (int j = 0; j < 12; ++j)
        for (int t = 0; t < 500 + 37 * pass; ++t)
          CHECK(e.add_transition(i, j, r.below(4) == 0 ? i : static_cast<int>(r.below(24))) == Status::Ok);
  CHECK_EQ(check_every_pair(e), 288);
}

TEST_MAIN()
