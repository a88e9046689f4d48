// The batch runner's movement figures (path, net displacement per window, steps that see no wall), its
// decision tally and its per-step record of decisions, value rows, ray distances and counts so far.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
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
  // drawn over the whole free space: in the open room some of 1000 poses come within 2.5 radii of each wall
  const std::vector<Pose> many = scatter_poses(open_room(), 1000, 11, clearance);
  double lo_x = 2, hi_x = -2, lo_y = 2, hi_y = -2;
  for (const Pose& p : many) {
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  }
  CHECK(lo_x < -2 + 2.5 * r && hi_x > 2 - 2.5 * r && lo_y < -2 + 2.5 * r && hi_y > 2 - 2.5 * r);
  // and every one of them keeps its clearance from the walls and from the others
  int too_close = 0;
  for (size_t k = 0; k < many.size(); ++k) {
    too_close += distance_to_walls(open_room(), many[k].x, many[k].y) < r + clearance;
    for (size_t j = 0; j < k; ++j)
      too_close += std::hypot(many[k].x - many[j].x, many[k].y - many[j].y) < 2 * r + clearance;
  }
  CHECK(too_close == 0);
  // more robots than the room holds: refused once the tries run out (a 30 cm room holds a dozen at most)
  Arena small = open_room();
  small.xmin = small.ymin = -0.15, small.xmax = small.ymax = 0.15;
  small.walls = {{-0.15, -0.15, 0.15, -0.15}, {0.15, -0.15, 0.15, 0.15}, {0.15, 0.15, -0.15, 0.15},
                 {-0.15, 0.15, -0.15, -0.15}};
  CHECK_THROWS_WITH(scatter_poses(small, 50, 7), "cannot place 50 robots in arena 'open'");
  CHECK(scatter_poses(small, 4, 7).size() == 4u);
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

// reports the modes of `modes` in turn (any value, in range or not); stands still
class ModeCycler final : public RobotController {
 public:
  explicit ModeCycler(std::vector<int> modes) : modes_(std::move(modes)) {}
  void begin_epoch() override {}
  void act(const float*, float* wheels) override {
    wheels[0] = wheels[1] = 0;
    d_ = StepDecision{modes_[t_ % modes_.size()], -1, -1, 0.0f};
    ++t_;
  }
  StepDecision last_decision() const override { return d_; }

 private:
  std::vector<int> modes_;
  size_t t_ = 0;
  StepDecision d_;
};

TEST_CASE("each mode from 0 to 2 is counted, a mode outside them is not and touches no other figure") {
  World w(open_room(), still());
  const int robot = w.add_robot();
  ModeCycler c({0, 1, 2, 3, -1, 0});
  const EpochStats s = run_epoch(w, robot, c, 12, nullptr);
  CHECK(s.modes[0] == 4 && s.modes[1] == 2 && s.modes[2] == 2);
  CHECK(s.path_m == 0.0 && s.net_m == 0.0 && s.collisions == 0 && s.windows == 0);
  // the same for robots run together
  World w2(open_room(), still());
  w2.add_robot();
  ModeCycler c2({3, 2, -1, 0});
  RobotController* controllers[1] = {&c2};
  Coverage* coverages[1] = {nullptr};
  const EpochStats t = run_together(w2, controllers, coverages, 8)[0];
  CHECK(t.modes[0] == 2 && t.modes[1] == 0 && t.modes[2] == 2);
  CHECK(t.path_m == 0.0 && t.collisions == 0);
}

TEST_CASE("driving along y and on a diagonal: the path and each window's net displacement are speed x time") {
  const double per_step = 0.5 * 2 * M_PI * 0.0205 * still().world.time_step;
  for (const double theta : {M_PI / 2, -M_PI / 2, M_PI / 4, 3 * M_PI / 4}) {
    Arena a = open_room();
    a.start = Pose{0, 0, theta};
    World w(a, still());
    const int robot = w.add_robot();
    Scripted c(500, 500);
    const EpochStats s = run_epoch(w, robot, c, 200, nullptr);
    CHECK_NEAR(s.path_m, 200 * per_step, 1e-4);
    CHECK(s.windows == 2);
    CHECK_NEAR(s.net_m, 200 * per_step, 1e-4);
    const Pose p = w.pose(robot);
    CHECK_NEAR(p.x, 200 * per_step * std::cos(theta), 1e-4);
    CHECK_NEAR(p.y, 200 * per_step * std::sin(theta), 1e-4);
  }
}

TEST_CASE("the ray record holds every step's distances, not the first step's alone") {
  Arena a = open_room();
  a.start = Pose{1.93, 0, 0};
  World w(a, still());
  const int robot = w.add_robot();
  Scripted c(0, 0);
  const int steps = 4;
  std::vector<float> rays(steps * 8, -1.0f), sensors(steps * 8, -1.0f);
  Recording rec;
  rec.rays = rays.data();
  rec.sensors = sensors.data();
  run_epoch(w, robot, c, steps, nullptr, rec);
  const double expected = (2.0 - 1.93 - 0.030) / std::cos(17.0 * M_PI / 180.0);
  for (int t = 0; t < steps; ++t) {
    CHECK_NEAR(rays[t * 8 + 0], expected, 2e-3);
    CHECK_NEAR(rays[t * 8 + 7], expected, 2e-3);
    CHECK(rays[t * 8 + 3] >= 0.0699f);
    CHECK(sensors[t * 8 + 0] > sensors[t * 8 + 3]);  // the wall ahead reads higher than nothing behind
  }
}

TEST_CASE("a tally without its array and a record with one of the two rows are left alone") {
  World w(open_room(), still());
  const int robot = w.add_robot();
  Scripted c(0, 0);
  Recording rec;
  rec.tally = DecisionTally{nullptr, 4, 2};  // sizes that every decision fits, but nothing to count into
  std::vector<float> q(6 * 3, 99.0f);
  rec.q_rows = q.data();  // the stay rows absent: neither row is written
  rec.row_width = 3;
  const EpochStats s = run_epoch(w, robot, c, 6, nullptr, rec);
  CHECK(s.modes[1] + s.modes[2] == 6);
  for (float v : q) CHECK(v == 99.0f);
}

TEST_CASE("an epoch's collisions and counts are its own, not those of the epochs before it") {
  Arena a = open_room();
  a.start = Pose{1.8, 0, 0};
  World w(a, still());
  const int robot = w.add_robot();
  Scripted c(800, 800);
  Coverage cov(a);
  const int steps = 120;
  const EpochStats first = run_epoch(w, robot, c, steps, &cov);
  CHECK(first.collisions > 0);
  std::vector<int32_t> counts(steps * 3, -1);
  Recording rec;
  rec.counts = counts.data();
  const int64_t before = w.collisions(robot);
  const EpochStats second = run_epoch(w, robot, c, steps, &cov, rec);
  CHECK(second.collisions == w.collisions(robot) - before);
  CHECK(second.collisions == first.collisions);  // the same start, the same noise-free run
  CHECK(counts[2] == 0);
  CHECK(counts[(steps - 1) * 3 + 2] == second.collisions);
}

// drives at constant speeds; counts its epochs
class Counted final : public RobotController {
 public:
  Counted(float left, float right) : left_(left), right_(right) {}
  void begin_epoch() override { ++epochs; }
  void act(const float*, float* wheels) override {
    wheels[0] = left_;
    wheels[1] = right_;
  }
  StepDecision last_decision() const override { return StepDecision{2, -1, -1, 0.0f}; }
  int epochs = 0;

 private:
  float left_, right_;
};

TEST_CASE("robots run together: each one's figures are those it makes alone, its collisions only this run's") {
  // three robots far apart, one pressing the wall x = 2, one spinning, one driving along y
  const std::vector<Pose> starts = {Pose{1.8, 0, 0}, Pose{-1, -1, 0}, Pose{-1, 0.5, M_PI / 2}};
  const float speeds[3][2] = {{800, 800}, {-700, 700}, {500, 500}};
  const int steps = 250;
  std::vector<EpochStats> alone;
  for (int r = 0; r < 3; ++r) {
    World w(open_room(), still());
    const int robot = w.add_robot(starts[r]);
    Counted c(speeds[r][0], speeds[r][1]);
    Coverage cov(open_room());
    alone.push_back(run_epoch(w, robot, c, steps, &cov, Recording{}, &starts[r]));
  }
  World w(open_room(), still());
  std::vector<Counted> cs;
  for (int r = 0; r < 3; ++r) {
    w.add_robot(starts[r]);
    cs.emplace_back(speeds[r][0], speeds[r][1]);
  }
  std::vector<Coverage> covs(3, Coverage(open_room()));
  RobotController* controllers[3] = {&cs[0], &cs[1], &cs[2]};
  Coverage* coverages[3] = {&covs[0], nullptr, &covs[2]};
  const std::vector<EpochStats> together = run_together(w, controllers, coverages, steps);
  CHECK(together.size() == 3u);
  for (int r = 0; r < 3; ++r) {
    CHECK(cs[r].epochs == 1);
    CHECK_NEAR(together[r].path_m, alone[r].path_m, 1e-6);
    CHECK_NEAR(together[r].net_m, alone[r].net_m, 1e-6);
    CHECK(together[r].windows == alone[r].windows);
    CHECK(together[r].free_steps == alone[r].free_steps);
    CHECK(together[r].modes[2] == steps);
    CHECK(together[r].collisions == alone[r].collisions);
    CHECK(together[r].p1 == (coverages[r] ? alone[r].p1 : 0));
    CHECK(together[r].p2 == (coverages[r] ? alone[r].p2 : 0));
  }
  CHECK(alone[0].collisions > 0 && alone[1].collisions == 0);
  CHECK(alone[0].p1 > 0 && alone[2].p1 > alone[0].p1);
  // a second run goes on from where the first stopped; the collisions are its own
  const int64_t before = w.collisions(0);
  const std::vector<EpochStats> again = run_together(w, controllers, coverages, 50);
  CHECK(before > 0);
  CHECK(again[0].collisions == w.collisions(0) - before);
  CHECK(again[0].collisions > 0 && again[0].collisions <= 50);
  CHECK(cs[0].epochs == 2 && cs[2].epochs == 2);
  CHECK_NEAR(again[2].path_m, 50 * 0.5 * 2 * M_PI * 0.0205 * still().world.time_step, 1e-4);
}

TEST_MAIN()
