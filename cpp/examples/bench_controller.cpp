// Benchmark (not a test): nanoseconds per controller step (decide + update)
// with n_s = 30 sensor and n_a = 16 action clusters, every window full.
// Usage: bench_controller [STEPS [SEED]]; prints one JSON object.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "evite/controller/benchmark.hpp"

namespace {
using BenchController = evite::ctl::Controller<32, 16, 500, 60>;
BenchController g_ctl(0);
}  // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 2000000L;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 0u;
  constexpr int kNs = 30, kNa = 16;
  if (evite::ctl::setup_benchmark(&g_ctl, kNs, kNa, seed) != evite::ctl::Status::Ok) return 1;
  auto now_ns = [] {
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
            .count());
  };
  std::uint64_t checksum = 0;
  const double ns = evite::ctl::time_steps(&g_ctl, steps, seed, now_ns, &checksum);
  std::printf(
      "{\"benchmark\": \"controller_step\", \"n_s\": %d, \"n_a\": %d, \"lambda\": 500, \"mu\": 60, "
      "\"steps\": %ld, \"ns_per_step\": %.1f, \"curious\": %u, \"exploratory\": %u, \"babbling\": %u, "
      "\"bytes\": %zu, \"checksum\": %llu}\n",
      kNs, kNa, steps, ns, g_ctl.mode_count(evite::ctl::Mode::Curious),
      g_ctl.mode_count(evite::ctl::Mode::Exploratory), g_ctl.mode_count(evite::ctl::Mode::Babbling),
      sizeof(BenchController), static_cast<unsigned long long>(checksum));
  return 0;
}
