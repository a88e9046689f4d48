// A controller whose tables outgrow a host core's caches takes other paths (the pruned sensor index above 192
// centres, transitions prefetched and recorded after the decision above 1 MiB of counts and windows) that must
// decide exactly as the plain ones: the same states, actions, modes, draws, scores, motor vectors and generator
// state as the controller gave before those paths existed (the hash below was recorded then, over this very run).
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "check.hpp"
#include "evite/controller/controller.hpp"

using namespace evite::ctl;

using Large = Controller<300, 16, 60, 20>;

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= b[k];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void value(const T& x) {
    add(&x, sizeof x);
  }
};

static std::uint64_t run(MotorVector motor_vector, std::uint64_t seed) {
  static Large c(0);
  c.reseed(seed);
  PortableRng r(seed);
  constexpr int kS = 300, kA = 16;
  static float s[kS * 8];
  float m[kA * 2], lo[kA * 2], hi[kA * 2];
  // uniform centres, and a quarter on a coarse lattice (duplicates: ties across the index's blocks and groups)
  for (int i = 0; i < kS; ++i)
    for (int d = 0; d < 8; ++d) s[i * 8 + d] = i % 4 == 0 ? 500.0f * static_cast<float>(r.below(3)) : 4095.0f * r.uniform01();
  for (int k = 0; k < kA * 2; ++k) {
    m[k] = -1000.0f + 2000.0f * r.uniform01();
    lo[k] = m[k] - 300.0f * r.uniform01();
    hi[k] = m[k] + 300.0f * r.uniform01();
  }
  ControllerParams p;
  p.lam = 60;
  p.mu = 20;
  p.babble_threshold = 3;
  p.motor_vector = motor_vector;
  CHECK(c.configure(p, kS, kA, s, m, lo, hi).ok());
  Fnv h;
  float in[8], out[2];
  int prev = 0;
  for (int t = 0; t < 30000; ++t) {
    if (t % 500 == 0) c.begin_epoch();
    // stay in the state a fifth of the time (transitions from the state itself), jump anywhere otherwise
    const int i = r.below(5) == 0 ? prev : static_cast<int>(r.below(kS));
    prev = i;
    const bool lattice = r.below(4) == 0;
    for (int d = 0; d < 8; ++d)
      in[d] = lattice ? 250.0f * static_cast<float>(r.below(5)) : s[i * 8 + d] + 40.0f * (r.uniform01() - 0.5f);
    Decision dd;
    CHECK(c.step(in, out, &dd) == Status::Ok);
    h.value(dd.state);
    h.value(dd.action);
    h.value(dd.mode);
    h.value(dd.draws);
    h.value(dd.used_centre);
    h.value(dd.score);
    h.value(dd.held);
    h.add(out, sizeof out);
  }
  h.add(c.rng().state(), 16);
  for (int k = 0; k < 3; ++k) h.value(c.mode_count(static_cast<Mode>(k)));
  CHECK(c.mode_count(Mode::Curious) > 10000u && c.mode_count(Mode::Babbling) > 0u);
  return h.h;
}

TEST_CASE("large_tables_decide_as_the_plain_paths_did") {
  const std::uint64_t redraw = run(MotorVector::Redraw, 3), hold = run(MotorVector::Hold, 4);
  std::printf("redraw %016llx hold %016llx\n", static_cast<unsigned long long>(redraw),
              static_cast<unsigned long long>(hold));
  CHECK_EQ(redraw, 0x961040a2a1909331ull);
  CHECK_EQ(hold, 0x3b0603d0f3578c51ull);
}

TEST_MAIN()
