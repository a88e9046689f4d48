// The batch runner's movement figures (path, net displacement per window, steps that see no wall), its
// decision tally and its per-step record of decisions, value rows, ray distances and counts so far.
#include <cmath>
#include <string>
#include <vector>

#include "check.hpp"
#include "rooms.hpp"
#include "sim/runner.hpp"

using namespace evite::sim;
using evite_test::open_room;

// constant wheel speeds; reports a decision whose state and action follow the step count
class Scripted final : public RobotController {
 public:
  Scripted(float left, float right) : left_(left), right_(right) {}
  void begin_epoch() override { t_ = 0; }
  void act(const float*, float* wheels) override {
    wheels[0] = left_;
    wheels[1] = right_;
    d_ = StepDecision{t_ % 3 == 0 ? 1 : 2, t_ % 4, t_ % 2, float(t_)};
    ++t_;
  }
  StepDecision last_decision() const override { return d_; }
  // rows that name the step and the column: q = 10 t + j, stay = -(10 t + j)
  void last_rows(float* q, float* stay, int n) const override {
    for (int j = 0; j < n; ++j) {
      q[j] = float(10 * (t_ - 1) + j);
      stay[j] = -q[j];
    }
  }

 private:
  float left_, right_;
  int t_ = 0;
  StepDecision d_;
};

static WorldDef still() {
  WorldDef def;
  def.world.motor_noise = 0;
  def.world.ir_noise_scale = 0;
  return def;
}

TEST_CASE("driving straight in the open: the path is speed x time, each window's net displacement is its path") {
  World w(open_room(), still());
  const int robot = w.add_robot();
  Scripted c(500, 500);
  const int steps = 350;  // three whole windows and half of one
  const EpochStats s = run_epoch(w, robot, c, steps, nullptr);
  const double per_step = 0.5 * 2 * M_PI * 0.0205 * still().world.time_step;  // half a revolution per second
  CHECK_NEAR(s.path_m, steps * per_step, 1e-4);
  CHECK(s.windows == steps / kDisplacementWindow);
  CHECK_NEAR(s.net_m / s.windows, kDisplacementWindow * per_step, 1e-4);
  CHECK(s.free_steps == steps);  // the walls are 2 m away, the IR range 7 cm
  CHECK(s.modes[1] + s.modes[2] == steps);
  CHECK(s.modes[1] == (steps + 2) / 3);
}

TEST_CASE("spinning on the spot: a path of zero length and no net displacement") {
  World w(open_room(), still());
  const int robot = w.add_robot();
  Scripted c(-700, 700);
  const EpochStats s = run_epoch(w, robot, c, 200, nullptr);
  CHECK(s.path_m < 1e-4);
  CHECK(s.windows == 2);
  CHECK(s.net_m < 1e-4);
}

TEST_CASE("a robot facing a wall in range counts no free step; the rays record the wall's distance") {
  Arena a = open_room();
  a.start = Pose{1.93, 0, 0};  // the body's front at 3.3 cm from the wall x = 2 (radius 3.7 cm)
  World w(a, still());
  const int robot = w.add_robot();
  Scripted c(0, 0);
  const int steps = 5;
  std::vector<float> rays(steps * 8);
  std::vector<int32_t> decisions(steps * 3);
  std::vector<float> scores(steps);
  Recording rec;
  rec.rays = rays.data();
  rec.decisions = decisions.data();
  rec.scores = scores.data();
  const EpochStats s = run_epoch(w, robot, c, steps, nullptr, rec);
  CHECK(s.free_steps == 0);
  // ps0 and ps7 sit 3 cm ahead of the centre and look 17 degrees either side of ahead
  const double expected = (2.0 - 1.93 - 0.030) / std::cos(17.0 * M_PI / 180.0);
  CHECK_NEAR(rays[0], expected, 2e-3);
  CHECK_NEAR(rays[7], expected, 2e-3);
  CHECK(rays[3] >= 0.0699f);  // ps3 looks backwards: nothing in range
  for (int t = 0; t < steps; ++t) {
    CHECK(decisions[t * 3] == (t % 3 == 0 ? 1 : 2));
    CHECK(decisions[t * 3 + 1] == t % 4);
    CHECK(decisions[t * 3 + 2] == t % 2);
    CHECK(scores[t] == float(t));
  }
}

// the tally of n_states x n_actions a scripted controller's `epochs` epochs of 8 steps leave
static std::vector<int64_t> tally_of(int n_states, int n_actions, int epochs) {
  World w(open_room(), still());
  const int robot = w.add_robot();
  Scripted c(0, 0);
  std::vector<int64_t> counts(size_t(n_states) * size_t(n_actions), 0);
  Recording rec;
  rec.tally = DecisionTally{counts.data(), n_states, n_actions};
  for (int e = 0; e < epochs; ++e) run_epoch(w, robot, c, 8, nullptr, rec);
  return counts;
}

TEST_CASE("the decision tally counts each (state, action) of the run and adds across epochs") {
  const std::vector<int64_t> counts = tally_of(4, 2, 2);
  // steps 0..7: state t % 4, action t % 2, so (0,0) (1,1) (2,0) (3,1) twice per epoch
  const int64_t expected[8] = {4, 0, 0, 4, 4, 0, 0, 4};
  for (int k = 0; k < 8; ++k) CHECK(counts[k] == expected[k]);
}

TEST_CASE("decisions outside the tally's sizes are not counted") {
  const std::vector<int64_t> counts = tally_of(2, 1, 1);  // states 2, 3 and action 1 fall outside
  CHECK(counts[0] == 2);  // t = 0, 4: state 0, action 0
  CHECK(counts[1] == 0);  // state 1 only ever comes with action 1
}

TEST_CASE("the record keeps each step's value rows as the controller gave them") {
  World w(open_room(), still());
  const int robot = w.add_robot();
  Scripted c(0, 0);
  const int steps = 6, width = 3;
  std::vector<float> q(steps * width, 99.0f), stay(steps * width, 99.0f);
  Recording rec;
  rec.q_rows = q.data();
  rec.stay_rows = stay.data();
  rec.row_width = width;
  run_epoch(w, robot, c, steps, nullptr, rec);
  for (int t = 0; t < steps; ++t)
    for (int j = 0; j < width; ++j) {
      CHECK(q[t * width + j] == float(10 * t + j));
      CHECK(stay[t * width + j] == -float(10 * t + j));
    }
}

TEST_CASE("the counts so far climb to the epoch's p1, p2 and collisions") {
  Arena a = open_room();
  a.start = Pose{1.8, 0, 0};  // heading for the wall x = 2, which it reaches and presses
  World w(a, still());
  const int robot = w.add_robot();
  Scripted c(800, 800);
  Coverage cov(a);
  const int steps = 120;
  std::vector<int32_t> counts(steps * 3, -1);
  Recording rec;
  rec.counts = counts.data();
  const EpochStats s = run_epoch(w, robot, c, steps, &cov, rec);
  CHECK(s.collisions > 0 && s.collisions < steps);
  CHECK(counts[(steps - 1) * 3] == s.p1);
  CHECK(counts[(steps - 1) * 3 + 1] == s.p2);
  CHECK(counts[(steps - 1) * 3 + 2] == s.collisions);
  CHECK(counts[2] == 0);  // the first step starts 13 cm from the wall
  for (int t = 1; t < steps; ++t)
    for (int k = 0; k < 3; ++k) CHECK(counts[t * 3 + k] >= counts[(t - 1) * 3 + k]);
  // without a coverage nothing is counted
  std::vector<int32_t> untouched(steps * 3, -1);
  rec.counts = untouched.data();
  run_epoch(w, robot, c, steps, nullptr, rec);
  CHECK(untouched[(steps - 1) * 3] == -1);
}

TEST_CASE("a controller without decisions reports none") {
  BraitenbergController b;
  const float ir[8] = {67, 67, 67, 67, 67, 67, 67, 67};
  float wheels[2];
  b.act(ir, wheels);
  const StepDecision d = b.last_decision();
  CHECK(d.mode == -1 && d.state == -1 && d.action == -1);
  float q[2] = {7, 7}, stay[2] = {7, 7};
  b.last_rows(q, stay, 2);
  CHECK(q[0] == 7 && q[1] == 7 && stay[0] == 7 && stay[1] == 7);
}

TEST_CASE("scattered poses: the start first, then n in all, inside the bounds, clear of the walls and of each other") {
  const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/field.arena");
  const double r = epuck::kBodyRadius, clearance = 0.005;
  const std::vector<Pose> poses = scatter_poses(a, 40, 7, clearance);
  CHECK(poses.size() == 40u);
  CHECK(poses[0].x == a.start.x && poses[0].y == a.start.y && poses[0].theta == a.start.theta);
  for (size_t k = 1; k < poses.size(); ++k) {
    const Pose& p = poses[k];
    CHECK(p.x >= a.xmin + r && p.x <= a.xmax - r && p.y >= a.ymin + r && p.y <= a.ymax - r);
    CHECK(p.theta >= 0 && p.theta < 2 * M_PI);
    CHECK(distance_to_walls(a, p.x, p.y) >= r + clearance);
    for (size_t j = 0; j < k; ++j) CHECK(std::hypot(p.x - poses[j].x, p.y - poses[j].y) >= 2 * r + clearance);
  }
  // spread over the field, not huddled in a corner: the poses reach into every quarter of it
  int quarters[4] = {0, 0, 0, 0};
  const double cx = 0.5 * (a.xmin + a.xmax), cy = 0.5 * (a.ymin + a.ymax);
  for (const Pose& p : poses) ++quarters[(p.x > cx ? 1 : 0) + (p.y > cy ? 2 : 0)];
  for (int q : quarters) CHECK(q > 0);
  // the same seed the same poses, none for n = 0 and the start alone for n = 1
  const std::vector<Pose> again = scatter_poses(a, 40, 7, clearance);
  for (size_t k = 0; k < poses.size(); ++k) CHECK(again[k].x == poses[k].x && again[k].theta == poses[k].theta);
  CHECK(scatter_poses(a, 0, 7).empty());
  CHECK(scatter_poses(a, 1, 7).size() == 1u);
  CHECK_THROWS_WITH(scatter_poses(open_room(), 100000, 7), "cannot place 100000 robots");
}

TEST_CASE("steps below 0 are refused, 0 steps are no step, by both runners") {
  World w(open_room(), still());
  const int robot = w.add_robot(Pose{});
  Scripted c(500, 500);
  CHECK_THROWS_WITH(run_epoch(w, robot, c, -1, nullptr, Recording{}), "steps must be >= 0");
  const EpochStats none = run_epoch(w, robot, c, 0, nullptr, Recording{});
  CHECK(none.path_m == 0 && none.collisions == 0);
  RobotController* controllers[1] = {&c};
  Coverage* coverages[1] = {nullptr};
  CHECK_THROWS_WITH(run_together(w, controllers, coverages, -1), "steps must be >= 0");
  CHECK(run_together(w, controllers, coverages, 0)[0].path_m == 0);
}

TEST_MAIN()
