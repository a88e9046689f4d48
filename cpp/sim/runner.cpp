#include "sim/runner.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/rng.hpp"

namespace evite::sim {

namespace {

// one robot's half of a control step: read the IR (and the ray distances, to
// count the steps that see no wall), let the controller decide (counting its
// mode), set the wheels; the world steps afterwards
inline StepDecision sense_and_act(World& world, int robot, RobotController& controller, float* ir, double* rays,
                                  float* wheels, EpochStats* stats) {
  world.sense(robot, ir, rays);
  bool seen = false;
  for (int k = 0; k < epuck::kNumIR; ++k) seen = seen || rays[k] < epuck::kIRRange;
  if (!seen) ++stats->free_steps;
  controller.act(ir, wheels);
  const StepDecision d = controller.last_decision();
  if (d.mode >= 0 && d.mode < kNumModes) ++stats->modes[d.mode];
  world.set_wheels(robot, wheels[0], wheels[1]);
  return d;
}

// the movement figures of one step from `from` to `to`: the path, and at each
// whole window's end the net displacement since the window began
inline void track(const Pose& from, const Pose& to, int t, Pose* window_start, EpochStats* s) {
  s->path_m += std::hypot(to.x - from.x, to.y - from.y);
  if ((t + 1) % kDisplacementWindow == 0) {
    s->net_m += std::hypot(to.x - window_start->x, to.y - window_start->y);
    ++s->windows;
    *window_start = to;
  }
}

// the coverage figures at an epoch's end
inline void read_coverage(const Coverage& c, EpochStats* s) {
  s->p1 = c.p1();
  s->p2 = c.p2();
  s->p1_centre = c.p1_centre();
  s->p2_centre = c.p2_centre();
  s->p1_run = c.p1_run();
  s->p2_run = c.p2_run();
  s->p2_run_epochs = c.p2_run_epochs();
  s->p1_run_centre = c.p1_run_centre();
  s->p2_run_centre = c.p2_run_centre();
}

}  // namespace

EpochStats run_epoch(World& world, int robot, RobotController& controller, int steps, Coverage* coverage,
                     const Recording& rec, const Pose* start_pose) {
  if (steps < 0) throw std::invalid_argument("steps must be >= 0");
  const Pose start = start_pose ? *start_pose : world.arena().start;
  world.reset_robot(robot, start);
  controller.begin_epoch();
  if (coverage) coverage->begin_epoch(start.x, start.y);
  const int64_t collisions0 = world.collisions(robot);

  EpochStats s;
  float ir[epuck::kNumIR];
  double rays[epuck::kNumIR];
  float wheels[2];
  Pose last = world.pose(robot), window_start = last;
  const DecisionTally& tally = rec.tally;
  for (int t = 0; t < steps; ++t) {
    const StepDecision d = sense_and_act(world, robot, controller, ir, rays, wheels, &s);
    world.step();
    const Pose p = world.pose(robot);
    if (coverage) coverage->update(p.x, p.y);
    track(last, p, t, &window_start, &s);
    last = p;
    if (tally.counts && d.state >= 0 && d.state < tally.n_states && d.action >= 0 && d.action < tally.n_actions)
      ++tally.counts[size_t(d.state) * tally.n_actions + d.action];
    if (rec.rays)
      for (int k = 0; k < epuck::kNumIR; ++k) rec.rays[size_t(t) * epuck::kNumIR + k] = float(rays[k]);
    if (rec.decisions) {
      rec.decisions[size_t(t) * 3] = d.mode;
      rec.decisions[size_t(t) * 3 + 1] = d.state;
      rec.decisions[size_t(t) * 3 + 2] = d.action;
    }
    if (rec.scores) rec.scores[t] = d.score;
    if (rec.q_rows && rec.stay_rows)
      controller.last_rows(rec.q_rows + size_t(t) * rec.row_width, rec.stay_rows + size_t(t) * rec.row_width,
                           rec.row_width);
    if (rec.counts && coverage) {
      rec.counts[size_t(t) * 3] = coverage->p1();
      rec.counts[size_t(t) * 3 + 1] = coverage->p2();
      rec.counts[size_t(t) * 3 + 2] = int32_t(world.collisions(robot) - collisions0);
    }
    if (rec.sensors)
      for (int k = 0; k < epuck::kNumIR; ++k) rec.sensors[size_t(t) * epuck::kNumIR + k] = ir[k];
    if (rec.motors) {
      rec.motors[size_t(t) * 2] = wheels[0];
      rec.motors[size_t(t) * 2 + 1] = wheels[1];
    }
    if (rec.poses) {
      rec.poses[size_t(t) * 3] = float(p.x);
      rec.poses[size_t(t) * 3 + 1] = float(p.y);
      rec.poses[size_t(t) * 3 + 2] = float(p.theta);
    }
  }
  if (coverage) read_coverage(*coverage, &s);
  s.collisions = world.collisions(robot) - collisions0;
  return s;
}

std::vector<EpochStats> run_together(World& world, RobotController* const* controllers, Coverage* const* coverages,
                                     int steps) {
  if (steps < 0) throw std::invalid_argument("steps must be >= 0");
  const int n = world.num_robots();
  std::vector<EpochStats> stats(n);
  std::vector<int64_t> collisions0(n);
  for (int r = 0; r < n; ++r) {
    collisions0[r] = world.collisions(r);
    controllers[r]->begin_epoch();
    const Pose p = world.pose(r);
    if (coverages[r]) coverages[r]->begin_epoch(p.x, p.y);
  }
  float ir[epuck::kNumIR];
  double rays[epuck::kNumIR];
  float wheels[2];
  std::vector<Pose> last(n), window_start(n);
  for (int r = 0; r < n; ++r) last[r] = window_start[r] = world.pose(r);
  for (int t = 0; t < steps; ++t) {
    for (int r = 0; r < n; ++r) sense_and_act(world, r, *controllers[r], ir, rays, wheels, &stats[r]);
    world.step();
    for (int r = 0; r < n; ++r) {
      const Pose p = world.pose(r);
      if (coverages[r]) coverages[r]->update(p.x, p.y);
      track(last[r], p, t, &window_start[r], &stats[r]);
      last[r] = p;
    }
  }
  for (int r = 0; r < n; ++r) {
    if (coverages[r]) read_coverage(*coverages[r], &stats[r]);
    stats[r].collisions = world.collisions(r) - collisions0[r];
  }
  return stats;
}

std::vector<Pose> scatter_poses(const Arena& arena, int n, uint64_t seed, double clearance) {
  std::vector<Pose> poses;
  if (n <= 0) return poses;
  poses.push_back(arena.start);
  WorldRng rng(seed);
  const double r = epuck::kBodyRadius;
  const int max_tries = 200000;
  for (int tries = 0; int(poses.size()) < n; ++tries) {
    if (tries > max_tries)
      throw std::runtime_error("cannot place " + std::to_string(n) + " robots in arena '" + arena.name + "'");
    const Pose p{arena.xmin + r + (arena.xmax - arena.xmin - 2 * r) * rng.uniform(),
                 arena.ymin + r + (arena.ymax - arena.ymin - 2 * r) * rng.uniform(), 2 * M_PI * rng.uniform()};
    if (distance_to_walls(arena, p.x, p.y) < r + clearance) continue;
    bool free = true;
    for (const Pose& q : poses)
      if (std::hypot(p.x - q.x, p.y - q.y) < 2 * r + clearance) free = false;
    if (free) poses.push_back(p);
  }
  return poses;
}

}  // namespace evite::sim
