#include "sim/bench.hpp"

#include <box2d/box2d.h>

#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "sim/coverage.hpp"
#include "sim/runner.hpp"
#include "sim/world.hpp"

namespace evite::sim {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Nearest : b2RayCastCallback {
  float ReportFixture(b2Fixture* f, const b2Vec2&, const b2Vec2&, float fraction) override {
    if (f->GetBody()->GetType() != b2_staticBody) return -1.0f;
    best = fraction;
    return fraction;
  }
  float best = 1.0f;
};
// the floor's robot-frame IR mounts: origin and ray direction, float
struct FloorMount {
  float x, y, c, s;
};

}  // namespace

BenchResult bench_sim(const Arena& arena, int64_t steps, int robots, uint64_t seed) {
  WorldDef def;
  def.seed = seed;
  World world(arena, def);
  const std::vector<Pose> poses = scatter_poses(arena, robots, seed);
  std::vector<BraitenbergController> ctrl(robots);
  std::vector<std::unique_ptr<Coverage>> cov;
  std::vector<RobotController*> cptr;
  std::vector<Coverage*> covptr;
  for (int r = 0; r < robots; ++r) {
    world.add_robot(poses[r]);
    cov.push_back(std::make_unique<Coverage>(arena));
    cptr.push_back(&ctrl[r]);
    covptr.push_back(cov.back().get());
  }
  BenchResult out;
  const double t0 = now_s();
  constexpr int64_t kChunk = 2000;  // epochs of 2,000 steps, as in the experiments
  for (int64_t done = 0; done < steps; done += kChunk)
    run_together(world, cptr.data(), covptr.data(), int(std::min<int64_t>(kChunk, steps - done)));
  out.seconds = now_s() - t0;
  out.robot_steps = steps * robots;
  return out;
}

BenchResult bench_raw_box2d(const Arena& arena, int64_t steps) {
  constexpr float s = float(kBox2DUnitsPerMetre);
  const WorldDef same;  // the simulator's own solver settings
  b2World world(b2Vec2(0, 0));
  world.SetContinuousPhysics(false);
  b2BodyDef wd;
  b2Body* walls = world.CreateBody(&wd);
  for (const Segment& w : arena.walls) {
    b2EdgeShape e;
    e.SetTwoSided(b2Vec2(float(w.x1) * s, float(w.y1) * s), b2Vec2(float(w.x2) * s, float(w.y2) * s));
    walls->CreateFixture(&e, 0.0f);
  }
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position.Set(float(arena.start.x) * s, float(arena.start.y) * s);
  b2Body* body = world.CreateBody(&bd);
  b2CircleShape disk;
  disk.m_radius = float(epuck::kBodyRadius) * s;
  body->CreateFixture(&disk, 1.0f);

  BenchResult out;
  float sink = 0;
  const double t0 = now_s();
  for (int64_t t = 0; t < steps; ++t) {
    const b2Vec2 p = body->GetPosition();
    const float a = body->GetAngle();
    for (int k = 0; k < epuck::kNumIR; ++k) {
      const float ang = a + float(epuck::kIRMounts[k].angle * M_PI / 180.0);
      Nearest cb;
      world.RayCast(&cb, p, p + float(epuck::kIRRange + epuck::kBodyRadius) * s * b2Vec2(std::cos(ang), std::sin(ang)));
      sink += cb.best;
    }
    // drive in a slow circle so that the body meets walls as in the real loop
    body->SetLinearVelocity(0.1f * s * b2Vec2(std::cos(a), std::sin(a)));
    body->SetAngularVelocity(sink > 0 && (t / 200) % 2 ? 1.5f : -1.0f);
    world.Step(float(epuck::kControlStep), same.velocity_iterations, same.position_iterations);
  }
  out.seconds = now_s() - t0;
  out.robot_steps = steps + (sink < 0 ? 1 : 0);
  return out;
}

BenchResult bench_floor(const Arena& arena, int64_t steps) {
  // the walls as float segments: start, direction, and the direction's squared length
  struct Wall {
    float x, y, dx, dy, len2;
  };
  std::vector<Wall> walls;  // built before the clock starts; the loop allocates nothing
  for (const Segment& w : arena.walls) {
    const float dx = float(w.x2 - w.x1), dy = float(w.y2 - w.y1);
    walls.push_back({float(w.x1), float(w.y1), dx, dy, dx * dx + dy * dy});
  }
  std::array<FloorMount, epuck::kNumIR> mounts{};
  for (int k = 0; k < epuck::kNumIR; ++k) {
    const double a = epuck::kIRMounts[k].angle * M_PI / 180.0;
    mounts[k] = {float(epuck::kIRMounts[k].x), float(epuck::kIRMounts[k].y), float(std::cos(a)), float(std::sin(a))};
  }
  const float range = float(epuck::kIRRange), radius = float(epuck::kBodyRadius), dt = float(epuck::kControlStep);
  // the Braitenberg controller's weights, on proximity (1 - distance / range) instead of the IR value
  constexpr float kWeights[epuck::kNumIR] = {1.0f, 0.8f, 0.4f, 0.0f, 0.0f, -0.4f, -0.8f, -1.0f};
  float x = float(arena.start.x), y = float(arena.start.y), theta = float(arena.start.theta);
  float sink = 0;
  BenchResult out;
  const double t0 = now_s();
  for (int64_t t = 0; t < steps; ++t) {
    const float c = std::cos(theta), s = std::sin(theta);
    // eight rays of kIRRange against every wall: the nearest hit's distance
    float turn = 0.0f, front = 0.0f;
    for (int k = 0; k < epuck::kNumIR; ++k) {
      const FloorMount& m = mounts[k];
      const float ox = x + c * m.x - s * m.y, oy = y + s * m.x + c * m.y;
      const float rx = (c * m.c - s * m.s) * range, ry = (s * m.c + c * m.s) * range;
      float best = 1.0f;
      for (const Wall& w : walls) {
        const float den = rx * w.dy - ry * w.dx;
        if (den == 0.0f) continue;
        const float qx = w.x - ox, qy = w.y - oy;
        const float tr = (qx * w.dy - qy * w.dx) / den, tw = (qx * ry - qy * rx) / den;
        if (tr >= 0.0f && tr < best && tw >= 0.0f && tw <= 1.0f) best = tr;
      }
      const float p = 1.0f - best;
      turn += kWeights[k] * p;
      if (k == 0 || k == 7) front += p;
    }
    // wheel speeds, then the differential drive's velocities (steps/s to m/s and rad/s)
    const float cruise = 500.0f;
    float left = cruise - 2000.0f * turn, right = cruise + 2000.0f * turn;
    if (front > 1.0f) left = -cruise, right = cruise;
    left = std::fmin(1000.0f, std::fmax(-1000.0f, left));
    right = std::fmin(1000.0f, std::fmax(-1000.0f, right));
    const float k = float(epuck::kRadPerStep * epuck::kWheelRadius);
    const float forward = 0.5f * k * (left + right), omega = k * (right - left) / float(epuck::kAxleLength);
    x += forward * c * dt;
    y += forward * s * dt;
    theta += omega * dt;
    // the disk pushed out of every wall it overlaps, along the line from the wall's nearest point
    for (const Wall& w : walls) {
      float u = ((x - w.x) * w.dx + (y - w.y) * w.dy) / w.len2;
      u = std::fmin(1.0f, std::fmax(0.0f, u));
      const float ex = x - (w.x + u * w.dx), ey = y - (w.y + u * w.dy);
      const float d2 = ex * ex + ey * ey;
      if (d2 < radius * radius && d2 > 0.0f) {
        const float d = std::sqrt(d2), push = (radius - d) / d;
        x += ex * push;
        y += ey * push;
      }
    }
    sink += x;
  }
  out.seconds = now_s() - t0;
  out.robot_steps = steps + (sink != sink ? 1 : 0);  // keeps the loop's result alive
  return out;
}

}  // namespace evite::sim
