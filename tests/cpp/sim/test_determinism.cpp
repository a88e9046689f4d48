// Determinism: a fixed scenario hashes to a golden value, the same on every rerun.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "check.hpp"
#include "sim/runner.hpp"

using namespace evite::sim;

// FNV-1a of n bytes, continuing from h
static uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
  const unsigned char* b = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  return h;
}

static constexpr uint64_t kFnvBasis = 1469598103934665603ull;

// FNV-1a over the recorded sensors, motors and poses of 3 epochs × 1,000 steps on `easy`, seed 42
static uint64_t scenario_hash() {
  const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/easy.arena");
  WorldDef def;
  def.seed = 42;
  def.world.time_step = epuck::kControlStep;  // the scenario's own step, whatever the world's default
  World w(a, def);
  const int robot = w.add_robot();
  w.add_robot(Pose{0.45, 0.5, 1.0});  // a second, idle robot in the world
  BraitenbergController ctrl;
  Coverage cov(a);
  const int steps = 1000;
  std::vector<float> s(steps * 8), m(steps * 2), p(steps * 3);
  uint64_t h = kFnvBasis;
  auto mix = [&h](const void* data, size_t n) { h = fnv1a(h, data, n); };
  for (int e = 0; e < 3; ++e) {
    const EpochStats st = run_epoch(w, robot, ctrl, steps, &cov, Recording{s.data(), m.data(), p.data()});
    mix(s.data(), s.size() * 4);
    mix(m.data(), m.size() * 4);
    mix(p.data(), p.size() * 4);
    mix(&st.p1, sizeof st.p1);
    mix(&st.p2, sizeof st.p2);
    mix(&st.collisions, sizeof st.collisions);
  }
  return h;
}

// the golden value; regenerate only for a deliberate change of the simulation (docs/testing.md, "The golden
// hash", says why it changed once)
static constexpr uint64_t kGolden = 0x58588e76ec994205ull;

// the bytes of arenas/easy.arena the golden value was made on: the scenario runs in the shipped arena, so an edit
// of it moves the trajectory, and this case names that cause
static constexpr uint64_t kArenaGolden = 0xab756186a3a0922cull;

TEST_CASE("the scenario's arena file is the one the golden hash was made on") {
  std::ifstream f(std::string(EVITE_ARENAS_DIR) + "/easy.arena", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const uint64_t h = fnv1a(kFnvBasis, bytes.data(), bytes.size());
  std::printf("  easy.arena hash 0x%016llxull\n", (unsigned long long)h);
  CHECK(!bytes.empty());
  CHECK(h == kArenaGolden);
}

// FNV-1a over both robots' poses and collision counts after every step of 3 epochs × 1,000 steps on `easy`, seed 42,
// each robot a Braitenberg avoider, the second started beside the first so that they meet: the contact models and
// noise settings that the default scenario leaves out (grip, friction, a second robot's disk in the rays)
static uint64_t two_robot_hash(const WorldDef& def) {
  const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/easy.arena");
  World w(a, def);
  w.add_robot();
  w.add_robot(Pose{a.start.x + 0.09, a.start.y, a.start.theta + 2.5});
  BraitenbergController c0, c1;
  RobotController* controllers[2] = {&c0, &c1};
  Coverage* coverages[2] = {nullptr, nullptr};
  uint64_t h = kFnvBasis;
  for (int e = 0; e < 3; ++e)
    for (int t = 0; t < 1000; ++t) {
      const std::vector<EpochStats> st = run_together(w, controllers, coverages, 1);
      for (int r = 0; r < 2; ++r) {
        const Pose q = w.pose(r);
        const int64_t hits = st[size_t(r)].collisions;
        h = fnv1a(h, &q, sizeof q);
        h = fnv1a(h, &hits, sizeof hits);
      }
    }
  return h;
}

// the golden values of the two-robot scenario, one per setting; regenerate only for a deliberate change
static const struct {
  const char* name;
  Contact contact;
  double motor_noise, ir_noise_scale;
  uint64_t golden;
} kTwoRobotCases[] = {
    {"grip", Contact::Grip, -1, -1, 0xbc859d90a38c3e1aull},
    {"friction", Contact::Friction, -1, -1, 0x1c8d27576602d8e1ull},
    {"motor noise without IR noise", Contact::Slide, 0.2, 0.0, 0x5ba3951dbad861d3ull},
};

TEST_CASE("two robots under each contact model and noise setting give their golden hashes") {
  for (const auto& c : kTwoRobotCases) {
    WorldDef def;
    def.seed = 42;
    def.world.contact = c.contact;
    if (c.motor_noise >= 0) def.world.motor_noise = c.motor_noise;
    if (c.ir_noise_scale >= 0) def.world.ir_noise_scale = c.ir_noise_scale;
    const uint64_t a = two_robot_hash(def), b = two_robot_hash(def);
    std::printf("  %s: hash 0x%016llxull\n", c.name, (unsigned long long)a);
    CHECK(a == b);
    CHECK(a == c.golden);
  }
}

TEST_CASE("the fixed scenario gives the golden hash, identically on reruns") {
  const uint64_t a = scenario_hash(), b = scenario_hash();
  std::printf("  scenario hash 0x%016llxull\n", (unsigned long long)a);
  CHECK(a == b);
  CHECK(a == kGolden);
}

// FNV-1a over every robot's pose after each of 500 steps of eight robots in `easy` under the grip model, each
// driving on a slow curve of its own into the walls and the others: most steps hold a robot that Box2D's step pushed
// into a wall or a robot, whose pose grip's bisection then settles to the last bit
static uint64_t grip_crowd_hash() {
  const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/easy.arena");
  WorldDef def;
  def.seed = 7;
  def.world.contact = Contact::Grip;
  def.world.motor_noise = 0.0;
  World w(a, def);
  for (const Pose& p : scatter_poses(a, 8, 13)) w.add_robot(p);
  uint64_t h = kFnvBasis;
  for (int t = 0; t < 500; ++t) {
    for (int r = 0; r < w.num_robots(); ++r) w.set_wheels(r, epuck::kMaxSpeed, epuck::kMaxSpeed * (0.8 + 0.02 * r));
    w.step();
    for (int r = 0; r < w.num_robots(); ++r) {
      const Pose q = w.pose(r);
      h = fnv1a(h, &q, sizeof q);
    }
  }
  return h;
}

TEST_CASE("eight robots pushing into the walls and each other under grip give their golden hash") {
  const uint64_t a = grip_crowd_hash(), b = grip_crowd_hash();
  std::printf("  grip crowd hash 0x%016llxull\n", (unsigned long long)a);
  CHECK(a == b);
  CHECK(a == 0x4bbe83603711bfa0ull);
}

TEST_MAIN()
