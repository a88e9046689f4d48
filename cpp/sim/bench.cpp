#include "sim/bench.hpp"

#include <box2d/box2d.h>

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

}  // namespace evite::sim
