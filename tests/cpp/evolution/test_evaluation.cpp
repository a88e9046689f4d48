// Batch evaluation: rollouts are reproducible and the fitness follows the clusters.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "check.hpp"
#include "evolution/evaluation.hpp"
#include "evolution/neural_controller.hpp"
#include "evite/random/splitmix64.hpp"
#include "sim/rng.hpp"
#include "sim/runner.hpp"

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

// the start pose of epoch e as jittered_start's documentation gives it, written out: a WorldRng seeded with the
// (e + 2)-th splitmix64 output of seed ^ 0x6A09E667F3BCC909; with start_jitter_m > 0, up to kJitterTries draws of
// (x, y) = start + start_jitter_m (N, N), the first inside the bounds by the radius and clear of the walls kept;
// then theta = start + start_jitter_rad N
static Pose oracle_start(const Arena& a, const RolloutDef& d, uint64_t seed, int epoch) {
  Pose p = a.start;
  if (d.start_jitter_m == 0.0 && d.start_jitter_rad == 0.0) return p;
  uint64_t sm = seed ^ 0x6A09E667F3BCC909ull, out = 0;
  for (int k = 0; k < epoch + 2; ++k) out = evite::random::splitmix64(sm);
  WorldRng rng(out);
  const double r = epuck::kBodyRadius;
  if (d.start_jitter_m > 0) {
    for (int t = 0; t < kJitterTries; ++t) {
      const double x = a.start.x + d.start_jitter_m * rng.normal();
      const double y = a.start.y + d.start_jitter_m * rng.normal();
      const bool inside = !(x < a.xmin + r) && !(x > a.xmax - r) && !(y < a.ymin + r) && !(y > a.ymax - r);
      if (inside && !(distance_to_walls(a, x, y) < r + kJitterClearance)) {
        p.x = x;
        p.y = y;
        break;
      }
    }
  }
  p.theta = a.start.theta + d.start_jitter_rad * rng.normal();
  return p;
}

static bool same_pose(const Pose& p, const Pose& q) { return p.x == q.x && p.y == q.y && p.theta == q.theta; }

// a square of side 2 h around the origin without walls: only the bounds keep a jittered start in
static Arena open_box(double h) {
  Arena a;
  a.name = "box";
  a.xmin = a.ymin = -h;
  a.xmax = a.ymax = h;
  a.start = Pose{0, 0, 0.25};
  return a;
}

TEST_CASE("jittered_start_is_the_documented_draw_of_its_own_stream") {
  const Arena a = easy();
  const std::pair<double, double> jitters[] = {{0.03, 0.5}, {0.03, 0.0}, {0.0, 0.5}, {0.2, 0.1}};
  for (const auto& [m, rad] : jitters) {
    RolloutDef d;
    d.start_jitter_m = m;
    d.start_jitter_rad = rad;
    for (uint64_t seed : {uint64_t(1), uint64_t(5), uint64_t(0xFFFFFFFFFFull)})
      for (int e = 0; e < 6; ++e) {
        const Pose p = jittered_start(a, d, seed, e), want = oracle_start(a, d, seed, e);
        CHECK(same_pose(p, want));
        CHECK((p.x != a.start.x) == (m > 0));  // the position moves exactly when its std is above 0
        CHECK((p.theta != a.start.theta) == (rad > 0));
      }
  }
  // the bounds alone, in a box without walls: a std of 10 cm sends most draws out of a 12 cm box
  RolloutDef d;
  d.start_jitter_m = 0.1;
  d.start_jitter_rad = 0.2;
  const Arena box = open_box(0.06);
  int moved = 0;
  for (int e = 0; e < 40; ++e) {
    const Pose p = jittered_start(box, d, 3, e);
    CHECK(same_pose(p, oracle_start(box, d, 3, e)));
    CHECK(std::fabs(p.x) <= 0.06 - epuck::kBodyRadius && std::fabs(p.y) <= 0.06 - epuck::kBodyRadius);
    moved += p.x != 0.0;
  }
  CHECK(moved == 40);
  // no draw fits (the box is narrower than the body): the start position, the heading drawn after every try
  const Arena tight = open_box(0.03);
  for (int e = 0; e < 3; ++e) {
    const Pose p = jittered_start(tight, d, 3, e);
    CHECK(p.x == 0.0 && p.y == 0.0);
    CHECK(same_pose(p, oracle_start(tight, d, 3, e)));
  }
}

TEST_CASE("a_jittered_start_drawn_exactly_on_a_bound_is_kept") {
  RolloutDef d;
  d.start_jitter_m = 0.01;
  d.start_jitter_rad = 0.0;
  const double r = epuck::kBodyRadius;
  Arena base = open_box(1.0);
  base.start = Pose{0.7, 0.7, 0.25};  // coordinates in the binade of the bounds, which then step finely enough
  const Pose first = oracle_start(base, d, 9, 0);  // the first draw, inside the wide box
  CHECK(first.x != 0.7 && first.y != 0.7);
  // each bound moved so that, less or plus the radius, it is that draw's coordinate to the last bit
  auto bound_at = [&](double v, double sign) {  // b with b + sign r == v exactly
    double b = v - sign * r;
    for (int k = 0; k < 64 && b + sign * r != v; ++k) b = std::nextafter(b, (b + sign * r < v) ? INFINITY : -INFINITY);
    return b;
  };
  for (int side = 0; side < 4; ++side) {
    Arena a = base;
    if (side == 0) a.xmin = bound_at(first.x, +1);
    if (side == 1) a.xmax = bound_at(first.x, -1);
    if (side == 2) a.ymin = bound_at(first.y, +1);
    if (side == 3) a.ymax = bound_at(first.y, -1);
    CHECK(a.xmin + r == first.x || a.xmax - r == first.x || a.ymin + r == first.y || a.ymax - r == first.y);
    const Pose p = jittered_start(a, d, 9, 0);
    CHECK(p.x == first.x && p.y == first.y);
  }
  // and a draw exactly at the clearance from a wall: a wall of one point level with it, at x + r + kJitterClearance
  Arena near = open_box(1.0);  // the start at the origin: the draw small, the wall in the binade of the clearance
  const Pose q = oracle_start(near, d, 9, 0);
  const double gap = r + kJitterClearance;
  double wx = q.x + gap;
  for (int k = 0; k < 256 && wx - q.x != gap; ++k) wx = std::nextafter(wx, wx - q.x < gap ? INFINITY : -INFINITY);
  near.walls = {Segment{wx, q.y, wx, q.y}};
  CHECK(distance_to_walls(near, q.x, q.y) == gap);
  const Pose p = jittered_start(near, d, 9, 0);
  CHECK(p.x == q.x && p.y == q.y);
}

TEST_CASE("a_rollout_is_its_epochs_run_one_after_another_in_one_world") {
  const Arena a = easy();
  std::vector<float> g(neural::kGenomeSize);
  WorldRng r(21);
  for (float& w : g) w = float(r.normal());
  RolloutDef d;
  d.steps = 60;
  d.epochs = 3;
  d.start_jitter_m = 0.02;
  d.start_jitter_rad = 0.4;
  const size_t n = size_t(d.epochs) * size_t(d.steps);
  std::vector<float> s(n * 8, NAN), m(n * 2, NAN), p(n * 3, NAN);
  std::vector<EpochStats> stats(3);
  rollout_genome(a, g.data(), 17, d, s.data(), m.data(), stats.data(), true, p.data());
  // the same by hand: one world seeded 17, the epochs in turn from their jittered starts, coverage throughout
  WorldDef wd;
  wd.seed = 17;
  wd.world = d.world;
  World w(a, wd);
  const int robot = w.add_robot();
  NeuralController c(g.data(), neural::kGenomeSize);
  Coverage cov(a);
  for (int e = 0; e < d.epochs; ++e) {
    std::vector<float> se(size_t(d.steps) * 8), me(size_t(d.steps) * 2), pe(size_t(d.steps) * 3);
    Recording rec;
    rec.sensors = se.data();
    rec.motors = me.data();
    rec.poses = pe.data();
    const Pose start = jittered_start(a, d, 17, e);
    const EpochStats st = run_epoch(w, robot, c, d.steps, &cov, rec, &start);
    const size_t off = size_t(e) * size_t(d.steps);
    CHECK(std::vector<float>(s.begin() + long(off * 8), s.begin() + long((off + d.steps) * 8)) == se);
    CHECK(std::vector<float>(m.begin() + long(off * 2), m.begin() + long((off + d.steps) * 2)) == me);
    CHECK(std::vector<float>(p.begin() + long(off * 3), p.begin() + long((off + d.steps) * 3)) == pe);
    CHECK(stats[e].p1 == st.p1 && stats[e].p1_run == st.p1_run && stats[e].collisions == st.collisions);
    CHECK(stats[e].path_m == st.path_m);
  }
  CHECK(stats[2].p1_run >= stats[0].p1 && stats[0].p1 > 0);
}

TEST_CASE("each_genome_scores_the_mean_entropy_of_its_own_epochs") {
  // three genomes of two epochs of 40 steps, each epoch's readings its own: genome g's epoch e steps through
  // 1 + g + 2 e sensor states (one reading each, far apart), the motors fixed
  const int genomes = 3, epochs = 2, steps = 40;
  std::vector<float> s(size_t(genomes) * epochs * steps * 8), m(size_t(genomes) * epochs * steps * 2, 0.0f);
  for (int g = 0; g < genomes; ++g)
    for (int e = 0; e < epochs; ++e)
      for (int t = 0; t < steps; ++t) {
        const int k = 1 + g + 2 * e, state = t % k;
        for (int c = 0; c < 8; ++c) s[((size_t(g) * epochs + e) * steps + t) * 8 + c] = float(1000 * state);
      }
  GrowingEpsilonClusters sc(8, 450), mc(2, 100);
  std::vector<double> f(genomes, -1.0);
  std::vector<int32_t> sl(size_t(genomes) * epochs * steps), ml(sl.size());
  ScoreDef def;
  def.sensor_space = evite::robot::SensorSpace::Raw;  // the readings as they are, 2.8 ε apart
  score_trajectories(s.data(), m.data(), genomes, epochs, steps, sc, mc, f.data(), sl.data(), ml.data(), 1, def);
  for (int g = 0; g < genomes; ++g) {
    double want = 0;
    for (int e = 0; e < epochs; ++e) {
      const int k = 1 + g + 2 * e;  // 40 steps over k states: 40 mod k of them once more
      double h = 0;
      for (int state = 0; state < k; ++state) {
        const double p = double(steps / k + (state < steps % k ? 1 : 0)) / steps;
        h -= p * std::log(p);
      }
      want += h / epochs;
    }
    CHECK_NEAR(f[g], want, 1e-12);
  }
  CHECK(f[0] < f[1] && f[1] < f[2]);
  CHECK(sc.size() == 5);  // states 0..4: genome 2's second epoch has five
}

TEST_CASE("score_trajectories_takes_no_genome_and_one_step_and_refuses_less") {
  std::vector<float> s(8, 0.0f), m(2, 0.0f);
  GrowingEpsilonClusters sc(8, 450), mc(2, 100);
  double f = -1;
  score_trajectories(s.data(), m.data(), 1, 1, 1, sc, mc, &f);  // one step: one state, entropy 0
  CHECK(f == 0.0);
  double untouched = -1;
  score_trajectories(s.data(), m.data(), 0, 1, 1, sc, mc, &untouched);  // no genome: nothing to score
  CHECK(untouched == -1);
  const int bad[][3] = {{-1, 1, 1}, {1, 0, 1}, {1, 1, 0}, {1, -1, 1}, {1, 1, -1}};
  for (const auto& b : bad)
    CHECK_THROWS_WITH(score_trajectories(s.data(), m.data(), b[0], b[1], b[2], sc, mc, &f), "empty epochs or steps");
}

TEST_CASE("the_entropies_of_no_step_are_zero") {
  const int32_t labels[1] = {3};
  CHECK(sensorimotor_entropy(labels, labels, 0) == 0.0);
  CHECK(label_entropy(labels, 0) == 0.0);
  CHECK(label_entropy(labels, -2) == 0.0);
  CHECK(sensorimotor_entropy(labels, labels, 1) == 0.0);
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
