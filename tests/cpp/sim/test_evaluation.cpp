// Batch evaluation: rollouts are reproducible and the fitness follows the clusters.
#include <cmath>
#include <string>
#include <vector>

#include "check.hpp"
#include "sim/evaluation.hpp"
#include "sim/neural_controller.hpp"

using namespace evite::sim;

static Arena easy() { return load_arena(std::string(EVITE_ARENAS_DIR) + "/easy.arena"); }

static std::vector<float> forward_genome() {
  // both output biases at 1: the robot drives straight at tanh(1) × 1000 steps/s
  std::vector<float> g(neural::kGenomeSize, 0.0f);
  g[neural::kOutputOffset + neural::kHidden] = 1.0f;
  g[neural::kOutputOffset + neural::kOutputStride + neural::kHidden] = 1.0f;
  return g;
}

TEST_CASE("same_seed_same_trajectory_other_seed_other") {
  const Arena a = easy();
  const auto g = forward_genome();
  RolloutDef d;
  d.steps = 300;
  std::vector<float> s1(300 * 8), m1(300 * 2), s2(300 * 8), m2(300 * 2), s3(300 * 8), m3(300 * 2);
  rollout_genome(a, g.data(), 7, d, s1.data(), m1.data(), nullptr);
  rollout_genome(a, g.data(), 7, d, s2.data(), m2.data(), nullptr);
  rollout_genome(a, g.data(), 8, d, s3.data(), m3.data(), nullptr);
  CHECK(s1 == s2 && m1 == m2);
  CHECK(s1 != s3);
  CHECK_NEAR(m1[0], 1000.0 * std::tanh(1.0), 1e-2);
}

TEST_CASE("a_still_robot_scores_zero") {
  const Arena a = easy();
  std::vector<float> g(neural::kGenomeSize, 0.0f);
  RolloutDef d;
  d.steps = 200;
  d.ir_noise_scale = 0.0;
  std::vector<float> s(200 * 8), m(200 * 2);
  rollout_genome(a, g.data(), 1, d, s.data(), m.data(), nullptr);
  EpsilonClusters sc(8, 450), mc(2, 500);
  double f = -1;
  score_trajectories(s.data(), m.data(), 1, 1, 200, sc, mc, &f);
  CHECK(f == 0.0);
  CHECK(sc.size() == 1 && mc.size() == 1);
}

TEST_CASE("fitness_equals_entropy_of_returned_labels") {
  const Arena a = easy();
  const auto g = forward_genome();
  RolloutDef d;
  d.steps = 500;
  d.epochs = 2;
  std::vector<float> s(2 * 500 * 8), m(2 * 500 * 2);
  rollout_genome(a, g.data(), 3, d, s.data(), m.data(), nullptr);
  EpsilonClusters sc(8, 450), mc(2, 100);
  std::vector<int32_t> sl(1000), ml(1000);
  double f = 0;
  score_trajectories(s.data(), m.data(), 1, 2, 500, sc, mc, &f, sl.data(), ml.data());
  const double h0 = sensorimotor_entropy(sl.data(), ml.data(), 500);
  const double h1 = sensorimotor_entropy(sl.data() + 500, ml.data() + 500, 500);
  CHECK_NEAR(f, 0.5 * (h0 + h1), 1e-12);
  CHECK(f > 0.0);  // it meets a wall: more than one sensor cluster
}

TEST_CASE("bad_rollout_def_is_refused") {
  const Arena a = easy();
  const auto g = forward_genome();
  RolloutDef d;
  d.epochs = 0;
  float s[8], m[2];
  CHECK_THROWS_WITH(rollout_genome(a, g.data(), 1, d, s, m, nullptr), "epochs must be >= 1");
}

TEST_MAIN()
