// Batch evaluation: rollouts are reproducible and the fitness follows the clusters.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "check.hpp"
#include "evolution/evaluation.hpp"
#include "evolution/neural_controller.hpp"
#include "sim/rng.hpp"

using namespace evite::sim;
using namespace evite::evolution;

static Arena easy() { return load_arena(std::string(EVITE_ARENAS_DIR) + "/easy.arena"); }

static std::vector<float> forward_genome() {
  // both output biases at 1: the robot drives straight at tanh(1) × 1000 steps/s
  std::vector<float> g(neural::kGenomeSize, 0.0f);
  g[neural::kOutputOffset + neural::kHidden] = 1.0f;
  g[neural::kOutputOffset + neural::kOutputStride + neural::kHidden] = 1.0f;
  return g;
}

// genome g rolled out in easy with the world seed `seed` for d's epochs and steps: (sensors, motors)
static std::pair<std::vector<float>, std::vector<float>> rolled_out(const std::vector<float>& g, uint64_t seed,
                                                                    const RolloutDef& d) {
  const size_t n = size_t(d.epochs) * size_t(d.steps);
  std::vector<float> s(n * 8), m(n * 2);
  rollout_genome(easy(), g.data(), seed, d, s.data(), m.data(), nullptr);
  return {s, m};
}

TEST_CASE("same_seed_same_trajectory_other_seed_other") {
  const auto g = forward_genome();
  RolloutDef d;
  d.steps = 300;
  const auto [s1, m1] = rolled_out(g, 7, d);
  const auto [s2, m2] = rolled_out(g, 7, d);
  const auto [s3, m3] = rolled_out(g, 8, d);
  CHECK(s1 == s2 && m1 == m2);
  CHECK(s1 != s3);
  CHECK_NEAR(m1[0], 1000.0 * std::tanh(1.0), 1e-2);
}

TEST_CASE("a_still_robot_scores_zero") {
  const Arena a = easy();
  std::vector<float> g(neural::kGenomeSize, 0.0f);
  RolloutDef d;
  d.steps = 200;
  d.world.ir_noise_scale = 0.0;
  std::vector<float> s(200 * 8), m(200 * 2);
  rollout_genome(a, g.data(), 1, d, s.data(), m.data(), nullptr);
  GrowingEpsilonClusters sc(8, 450), mc(2, 500);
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
  GrowingEpsilonClusters sc(8, 450), mc(2, 100);
  std::vector<int32_t> sl(1000), ml(1000);
  double f = 0;
  score_trajectories(s.data(), m.data(), 1, 2, 500, sc, mc, &f, sl.data(), ml.data());
  const double h0 = sensorimotor_entropy(sl.data(), ml.data(), 500);
  const double h1 = sensorimotor_entropy(sl.data() + 500, ml.data() + 500, 500);
  CHECK_NEAR(f, 0.5 * (h0 + h1), 1e-12);
  CHECK(f > 0.0);  // it meets a wall: more than one sensor cluster
}

// ε-clustering by full scan, the oracle: the nearest centre within ε (ties: the oldest) or a new one
static std::vector<int32_t> brute_epsilon_labels(const std::vector<float>& v, int dim, double eps) {
  std::vector<float> centres;
  std::vector<int32_t> labels;
  for (size_t r = 0; r < v.size() / size_t(dim); ++r) {
    int best = -1;
    double best_d = 0;
    for (size_t c = 0; c < centres.size() / size_t(dim); ++c) {
      double d = 0;
      for (int k = 0; k < dim; ++k) d += double(v[r * dim + k] - centres[c * dim + k]) * (v[r * dim + k] - centres[c * dim + k]);
      if (d <= eps * eps && (best < 0 || d < best_d)) {
        best = int(c);
        best_d = d;
      }
    }
    if (best < 0) {
      best = int(centres.size() / size_t(dim));
      centres.insert(centres.end(), v.begin() + long(r * dim), v.begin() + long((r + 1) * dim));
    }
    labels.push_back(best);
  }
  return labels;
}

TEST_CASE("scoring_clusters_the_sensor_vectors_in_the_chosen_space") {
  RolloutDef d;
  d.steps = 400;
  const auto [s, m] = rolled_out(forward_genome(), 5, d);
  const evite::robot::SensorSpace spaces[] = {evite::robot::SensorSpace::Raw, evite::robot::SensorSpace::Distance,
                                              evite::robot::SensorSpace::Log};
  std::vector<int> counts;
  for (auto space : spaces) {
    ScoreDef def;
    def.sensor_space = space;
    GrowingEpsilonClusters sc(8, 450), mc(2, 100);
    std::vector<int32_t> sl(400), ml(400);
    double f = 0;
    score_trajectories(s.data(), m.data(), 1, 1, 400, sc, mc, &f, sl.data(), ml.data(), 1, def);
    std::vector<float> t(s.size());
    evite::robot::sensor_transform(space, def.ir_table, s.data(), t.data(), long(s.size()));
    CHECK(sl == brute_epsilon_labels(t, 8, 450));
    CHECK_NEAR(f, sensorimotor_entropy(sl.data(), ml.data(), 400), 1e-12);
    counts.push_back(sc.size());
  }
  // far from walls raw readings sit within ε of each other, linear-in-distance ones do not
  CHECK(counts[1] > counts[0]);
  CHECK(counts[2] > counts[0]);
}

TEST_CASE("phase1_entropies_of_a_hand_made_trajectory") {
  // 8 steps: sensor clusters 0 0 0 0 1 1 2 2, motor clusters 0 1 0 1 0 0 0 0
  const int32_t s[8] = {0, 0, 0, 0, 1, 1, 2, 2};
  const int32_t a[8] = {0, 1, 0, 1, 0, 0, 0, 0};
  // pairs (0,0) x2, (0,1) x2, (1,0) x2, (2,0) x2: ln 4
  CHECK_NEAR(phase1_entropy(Phase1Entropy::Pairs, s, a, 8), std::log(4.0), 1e-12);
  // sensor 1/2, 1/4, 1/4: 1.5 ln 2
  CHECK_NEAR(phase1_entropy(Phase1Entropy::Sensor, s, a, 8), 1.5 * std::log(2.0), 1e-12);
  // motor 6/8, 2/8: -(3/4 ln 3/4 + 1/4 ln 1/4)
  const double hm = -(0.75 * std::log(0.75) + 0.25 * std::log(0.25));
  CHECK_NEAR(phase1_entropy(Phase1Entropy::Sum, s, a, 8), 1.5 * std::log(2.0) + hm, 1e-12);
  CHECK_NEAR(label_entropy(a, 8), hm, 1e-12);
}

TEST_CASE("fitness_follows_the_chosen_entropy") {
  const Arena a = easy();
  // a random network: its commands change with its readings
  std::vector<float> g(neural::kGenomeSize);
  evite::sim::WorldRng r(12);
  for (float& w : g) w = float(r.normal());
  RolloutDef d;
  d.steps = 300;
  d.epochs = 2;
  std::vector<float> s(600 * 8), m(600 * 2);
  rollout_genome(a, g.data(), 9, d, s.data(), m.data(), nullptr);
  const Phase1Entropy kinds[] = {Phase1Entropy::Pairs, Phase1Entropy::Sensor, Phase1Entropy::Sum};
  double f[3];
  for (int k = 0; k < 3; ++k) {
    ScoreDef def;
    def.entropy = kinds[k];
    GrowingEpsilonClusters sc(8, 450), mc(2, 20);
    std::vector<int32_t> sl(600), ml(600);
    score_trajectories(s.data(), m.data(), 1, 2, 300, sc, mc, &f[k], sl.data(), ml.data(), 1, def);
    const double e0 = phase1_entropy(kinds[k], sl.data(), ml.data(), 300);
    const double e1 = phase1_entropy(kinds[k], sl.data() + 300, ml.data() + 300, 300);
    CHECK_NEAR(f[k], 0.5 * (e0 + e1), 1e-12);
  }
  // H(S) <= H(S, A) <= H(S) + H(A), strictly when the commands vary with the readings
  CHECK(f[1] < f[0] && f[0] < f[2]);
}

TEST_CASE("start_jitter_draws_free_poses_from_its_own_stream") {
  const Arena a = easy();
  RolloutDef d;
  CHECK(jittered_start(a, d, 5, 0).x == a.start.x && jittered_start(a, d, 5, 3).theta == a.start.theta);
  d.start_jitter_m = 0.03;
  d.start_jitter_rad = 0.5;
  double sx = 0, sxx = 0, st = 0, stt = 0;
  const int n = 400;
  for (int e = 0; e < n; ++e) {
    const Pose p = jittered_start(a, d, 5, e);
    const Pose q = jittered_start(a, d, 5, e);
    CHECK(p.x == q.x && p.y == q.y && p.theta == q.theta);  // a function of (seed, epoch)
    CHECK(distance_to_walls(a, p.x, p.y) >= epuck::kBodyRadius + kJitterClearance);
    sx += p.x - a.start.x;
    sxx += (p.x - a.start.x) * (p.x - a.start.x);
    st += p.theta - a.start.theta;
    stt += (p.theta - a.start.theta) * (p.theta - a.start.theta);
  }
  // the start sits 0.049 m from the bottom wall and 0.095 m from the left one: x is barely cut
  CHECK(std::fabs(std::sqrt(sxx / n) - 0.03) < 0.006);
  CHECK(std::fabs(std::sqrt(stt / n) - 0.5) < 0.06 && std::fabs(st / n) < 0.08);
  CHECK(jittered_start(a, d, 5, 0).x != jittered_start(a, d, 6, 0).x);
  // a jittered rollout starts from the jittered pose and is reproducible
  const auto g = forward_genome();
  d.steps = 50;
  d.epochs = 2;
  std::vector<float> s1(100 * 8), m1(100 * 2), s2(100 * 8), m2(100 * 2), s0(100 * 8), m0(100 * 2);
  rollout_genome(a, g.data(), 7, d, s1.data(), m1.data(), nullptr);
  rollout_genome(a, g.data(), 7, d, s2.data(), m2.data(), nullptr);
  CHECK(s1 == s2);
  RolloutDef plain = d;
  plain.start_jitter_m = plain.start_jitter_rad = 0.0;
  rollout_genome(a, g.data(), 7, plain, s0.data(), m0.data(), nullptr);
  CHECK(s1 != s0);
  d.start_jitter_m = -1;
  CHECK_THROWS_WITH(rollout_genome(a, g.data(), 7, d, s1.data(), m1.data(), nullptr), "start_jitter_m");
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
