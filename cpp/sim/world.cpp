#include "sim/world.hpp"

#include "evite/fields/text.hpp"
#include "evite/random/splitmix64.hpp"
#include "sim/box2d_clock.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace evite::sim {

namespace {

constexpr double kScale = kBox2DUnitsPerMetre;

// precomputed robot-frame mounts: position and ray direction
struct MountTrig {
  double x, y, c, s;
};
const std::array<MountTrig, epuck::kNumIR>& mounts() {
  static const std::array<MountTrig, epuck::kNumIR> m = [] {
    std::array<MountTrig, epuck::kNumIR> out{};
    for (int k = 0; k < epuck::kNumIR; ++k) {
      const double a = epuck::kIRMounts[k].angle * M_PI / 180.0;
      out[k] = {epuck::kIRMounts[k].x, epuck::kIRMounts[k].y, std::cos(a), std::sin(a)};
    }
    return out;
  }();
  return m;
}

void check_def(const WorldDef& d) {
  fields::check_ranges(d.world);
  if (d.velocity_iterations < 1 || d.position_iterations < 1)
    throw std::invalid_argument("WorldDef.velocity_iterations and position_iterations must be >= 1");
}

}  // namespace

// metres from a robot's centre within which its IR rays lie: the sensors sit inside the disk
constexpr double kRayReach = epuck::kBodyRadius + epuck::kIRRange;

// metres within which another robot's disk can meet a robot's ray (centre to centre), with a millimetre to spare
constexpr double kRobotReach = kRayReach + epuck::kBodyRadius + 1e-3;
// the robot grid's square: wider than kRobotReach, so that robots within it lie in adjacent squares
constexpr double kRobotSquare = kRobotReach + 1e-3;
// up to this many robots, each robot's rays test every other robot; beyond, those of the squares around it
constexpr int kGridRobots = 8;

World::World(const Arena& arena, const WorldDef& def)
    : arena_(arena), def_(def), wall_rays_(arena_, kScale, kRayReach) {
  grid_nx_ = std::max(1, int(std::ceil((arena_.xmax - arena_.xmin) / kRobotSquare)));
  grid_ny_ = std::max(1, int(std::ceil((arena_.ymax - arena_.ymin) / kRobotSquare)));
  grid_first_.assign(size_t(grid_nx_) * grid_ny_ + 1, 0);
  grid_next_.assign(size_t(grid_nx_) * grid_ny_, 0);
  check_def(def_);
  static_cast<void>(box2d_clock_is_off());  // links box2d_clock.cpp, Box2D's profiling clock
  world_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  // at most 3.2 cm per step against a 3.7 cm radius (kMaxTimeStep): no tunnelling, so no time-of-impact pass
  world_->SetContinuousPhysics(false);
  world_->SetAllowSleeping(false);

  b2BodyDef wall_def;  // one static body holds every wall
  b2Body* walls = world_->CreateBody(&wall_def);
  for (const Segment& s : arena_.walls) {
    b2EdgeShape edge;
    edge.SetTwoSided(b2Vec2(float(s.x1 * kScale), float(s.y1 * kScale)), b2Vec2(float(s.x2 * kScale), float(s.y2 * kScale)));
    b2FixtureDef fd;
    fd.shape = &edge;
    fd.friction = def_.world.contact == Contact::Friction ? float(def_.world.wall_friction) : 0.0f;
    fd.userData.pointer = 0;
    walls->CreateFixture(&fd);
  }
}

World::~World() = default;

void World::check_robot(int robot) const {
  if (robot < 0 || robot >= num_robots())
    throw std::out_of_range("robot index " + std::to_string(robot) + " not in [0, " + std::to_string(num_robots()) + ")");
}

int World::add_robot(const Pose& pose) {
  const int index = num_robots();
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position.Set(float(pose.x * kScale), float(pose.y * kScale));
  bd.angle = float(pose.theta);
  bd.fixedRotation = false;
  b2Body* body = world_->CreateBody(&bd);
  b2CircleShape disk;
  disk.m_radius = float(epuck::kBodyRadius * kScale);
  b2FixtureDef fd;
  fd.shape = &disk;
  fd.density = float(epuck::kMass / (M_PI * disk.m_radius * disk.m_radius));
  fd.friction = def_.world.contact == Contact::Friction ? float(def_.world.wall_friction) : 0.0f;
  fd.restitution = 0.0f;
  fd.userData.pointer = uintptr_t(index + 1);
  body->CreateFixture(&fd);

  Robot r;
  r.body = body;
  uint64_t sm = def_.seed;
  uint64_t stream = random::splitmix64(sm);
  for (int k = 0; k < index; ++k) stream = random::splitmix64(sm);
  r.rng.reseed(stream);
  robots_.push_back(r);
  others_scratch_.resize(robots_.size());
  robot_grid_ok_ = false;
  return index;
}

void World::index_robots() const {
  // a stable counting sort of the robots by square: each square's robots in index order
  const int n = num_robots();
  grid_square_.resize(size_t(n));
  grid_robots_.resize(size_t(n));
  std::fill(grid_first_.begin(), grid_first_.end(), 0);
  for (int r = 0; r < n; ++r) {
    const b2Vec2 p = robots_[size_t(r)].body->GetPosition();
    // clamped to the grid: a robot outside the bounds sits in the edge square, still next to its neighbours'
    const int ix = std::clamp(int(std::floor((p.x / kScale - arena_.xmin) / kRobotSquare)), 0, grid_nx_ - 1);
    const int iy = std::clamp(int(std::floor((p.y / kScale - arena_.ymin) / kRobotSquare)), 0, grid_ny_ - 1);
    grid_square_[size_t(r)] = iy * grid_nx_ + ix;
    ++grid_first_[size_t(iy * grid_nx_ + ix) + 1];
  }
  for (size_t k = 1; k < grid_first_.size(); ++k) grid_first_[k] += grid_first_[k - 1];
  std::vector<int>& next = grid_next_;  // where each square's next robot goes
  std::copy(grid_first_.begin(), grid_first_.end() - 1, next.begin());
  for (int r = 0; r < n; ++r) grid_robots_[size_t(next[size_t(grid_square_[size_t(r)])]++)] = r;
  robot_grid_ok_ = true;
}

int World::robots_near(int robot, int* out) const {
  const int n = num_robots();
  int m = 0;
  if (n <= kGridRobots || !robot_grid_) {
    for (int other = 0; other < n; ++other)
      if (other != robot) out[m++] = other;
    return m;
  }
  if (!robot_grid_ok_) index_robots();
  const int sq = grid_square_[size_t(robot)], ix = sq % grid_nx_, iy = sq / grid_nx_;
  for (int y = std::max(0, iy - 1); y <= std::min(grid_ny_ - 1, iy + 1); ++y)
    for (int x = std::max(0, ix - 1); x <= std::min(grid_nx_ - 1, ix + 1); ++x) {
      const int k = y * grid_nx_ + x;
      for (int g = grid_first_[size_t(k)]; g < grid_first_[size_t(k) + 1]; ++g)
        if (grid_robots_[size_t(g)] != robot) out[m++] = grid_robots_[size_t(g)];
    }
  std::sort(out, out + m);  // the order in which a test of every robot meets them
  return m;
}

void World::reset_robot(int robot, const Pose& pose) {
  check_robot(robot);
  Robot& r = robots_[robot];
  r.body->SetTransform(b2Vec2(float(pose.x * kScale), float(pose.y * kScale)), float(pose.theta));
  r.body->SetLinearVelocity(b2Vec2(0, 0));
  r.body->SetAngularVelocity(0);
  r.left = r.right = 0;
  r.in_contact = false;
  robot_grid_ok_ = false;
}

void World::set_wheels(int robot, double left, double right) {
  check_robot(robot);
  auto clamp = [](double v) { return v > epuck::kMaxSpeed ? epuck::kMaxSpeed : (v < -epuck::kMaxSpeed ? -epuck::kMaxSpeed : v); };
  if (!std::isfinite(left) || !std::isfinite(right)) throw std::invalid_argument("wheel speeds must be finite");
  robots_[robot].left = clamp(left);
  robots_[robot].right = clamp(right);
}

std::array<double, epuck::kNumIR> World::ray_distances(int robot) const {
  check_robot(robot);
  const b2Transform& xf = robots_[robot].body->GetTransform();
  const double c = xf.q.c, s = xf.q.s, px = xf.p.x / kScale, py = xf.p.y / kScale;

  // each ray's end points in Box2D's units, as Box2D's ray cast would take them
  Ray rays[epuck::kNumIR];
  const auto& m = mounts();
  for (int k = 0; k < epuck::kNumIR; ++k) {
    const double sx = px + c * m[k].x - s * m[k].y, sy = py + s * m[k].x + c * m[k].y;
    const double dx = c * m[k].c - s * m[k].s, dy = s * m[k].c + c * m[k].s;
    rays[k] = Ray{float(sx * kScale), float(sy * kScale), float((sx + dx * epuck::kIRRange) * kScale),
                  float((sy + dy * epuck::kIRRange) * kScale)};
  }
  // the walls within reach (a grid built once), then the other robots' disks within reach
  wall_rays_.cast(px, py, rays, epuck::kNumIR);
  const float radius = float(epuck::kBodyRadius * kScale);
  const double near = kRobotReach * kScale, near2 = near * near;
  // every other robot, or with many robots those of the squares around this one; in index order either way
  int* nearby = others_scratch_.data();
  const int n_near = robots_near(robot, nearby);
  for (int k = 0; k < n_near; ++k) {
    const int other = nearby[k];
    const b2Vec2 q = robots_[other].body->GetTransform().p;
    const double ox = q.x - xf.p.x, oy = q.y - xf.p.y;
    if (ox * ox + oy * oy > near2) continue;
    for (Ray& ray : rays) cast_circle(q.x, q.y, radius, &ray);
  }
  std::array<double, epuck::kNumIR> out{};
  for (int k = 0; k < epuck::kNumIR; ++k) out[k] = double(rays[k].max_fraction) * epuck::kIRRange;
  return out;
}

void World::sense(int robot, float* out, double* distances) {
  const std::array<double, epuck::kNumIR> d = ray_distances(robot);
  if (distances) std::copy(d.begin(), d.end(), distances);
  WorldRng& rng = robots_[robot].rng;
  const robot::IrCurve& curve = robot::ir_curve(def_.world.ir_table);
  for (int k = 0; k < epuck::kNumIR; ++k) {
    double value, frac;
    robot::ir_lookup(curve, d[k], &value, &frac);
    if (def_.world.ir_noise_scale > 0) value += rng.normal() * frac * def_.world.ir_noise_scale * value;
    out[k] = float(value < 0 ? 0 : (value > epuck::kIRMaxValue ? epuck::kIRMaxValue : value));
  }
}

double World::clearance(int robot, double x, double y) const {
  double c = distance_to_walls(arena_, x, y) - epuck::kBodyRadius;
  for (int k = 0; k < num_robots(); ++k) {
    if (k == robot) continue;
    const b2Vec2 q = robots_[k].body->GetPosition();
    c = std::min(c, std::hypot(x - q.x / kScale, y - q.y / kScale) - 2 * epuck::kBodyRadius);
  }
  return c;
}

void World::grip(int robot, double x0, double y0) {
  b2Body* b = robots_[robot].body;
  const b2Vec2 p1 = b->GetPosition();
  const double x1 = p1.x / kScale, y1 = p1.y / kScale;
  const double hx = b->GetTransform().q.c, hy = b->GetTransform().q.s;
  // the step's displacement along the heading; the part across it is dropped
  const double s = (x1 - x0) * hx + (y1 - y0) * hy;
  // no deeper into a wall or robot than the pose before or after Box2D's step
  const double floor = std::min({0.0, clearance(robot, x0, y0), clearance(robot, x1, y1)}) - 1e-9;
  auto fits = [&](double f) { return clearance(robot, x0 + f * s * hx, y0 + f * s * hy) >= floor; };
  double f = 1.0;
  if (!fits(1.0)) {
    // the largest fraction that fits, by bisection (0, the pose before, always does)
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? lo : hi) = mid;
    }
    f = lo;
  }
  b->SetTransform(b2Vec2(float((x0 + f * s * hx) * kScale), float((y0 + f * s * hy) * kScale)), b->GetAngle());
}

void World::step() {
  // where each body starts the step (for the grip model)
  std::vector<b2Vec2>& start = step_start_;
  if (def_.world.contact == Contact::Grip) {
    start.resize(robots_.size());
    for (size_t k = 0; k < robots_.size(); ++k) start[k] = robots_[k].body->GetPosition();
  }
  // drive every body by the velocity its noisy wheel speeds give
  for (Robot& r : robots_) {
    double left = r.left, right = r.right;
    if (def_.world.motor_noise > 0) {
      left += r.rng.normal() * def_.world.motor_noise * std::fabs(left);
      right += r.rng.normal() * def_.world.motor_noise * std::fabs(right);
    }
    double forward, omega;
    epuck::differential_drive(left, right, &forward, &omega);
    const b2Rot& q = r.body->GetTransform().q;
    r.body->SetLinearVelocity(b2Vec2(float(forward * q.c * kScale), float(forward * q.s * kScale)));
    r.body->SetAngularVelocity(float(omega));
  }
  world_->Step(float(def_.world.time_step), def_.velocity_iterations, def_.position_iterations);
  ++steps_;
  robot_grid_ok_ = false;
  // contact after the step counts as a collision
  for (Robot& r : robots_) {
    bool touching = false;
    for (b2ContactEdge* e = r.body->GetContactList(); e; e = e->next)
      if (e->contact->IsTouching()) {
        touching = true;
        break;
      }
    r.in_contact = touching;
    r.collisions += touching ? 1 : 0;
  }
  // wheels that cannot slip: a body pushed by a contact keeps only its motion along its heading
  if (def_.world.contact == Contact::Grip)
    for (size_t k = 0; k < robots_.size(); ++k)
      if (robots_[k].in_contact) grip(int(k), start[k].x / kScale, start[k].y / kScale);
}

Pose World::pose(int robot) const {
  check_robot(robot);
  const b2Body* b = robots_[robot].body;
  return Pose{b->GetPosition().x / kScale, b->GetPosition().y / kScale, b->GetAngle()};
}

}  // namespace evite::sim
