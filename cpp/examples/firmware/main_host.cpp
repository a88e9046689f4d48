// The firmware example on the host: the fake hardware prints to stdout.
// Usage: firmware_host [SEED [STEPS [EXPECTED_CHECKSUM_HEX]]]
// (defaults 2014 and 500); with a checksum, exits 1 when the run's differs.
#include <cstdio>
#include <cstdlib>

#include "firmware.hpp"

namespace {
struct StdoutSink {
  void put(const char* s) { std::fputs(s, stdout); }
};
evite::example::FirmwareController g_learner(0), g_runner(0);
std::uint8_t g_table[evite::example::kTableCapacity];
}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 2014u;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 500;
  StdoutSink out;
  std::uint32_t checksum = 0;
  const int rc = evite::example::run_firmware(out, g_learner, g_runner, g_table, seed, steps, &checksum);
  if (rc != 0) {
    std::fprintf(stderr, "firmware failed: %s\n", evite::ctl::status_name(static_cast<evite::ctl::Status>(rc)));
    return rc;
  }
  if (argc > 3) {
    const unsigned long want = std::strtoul(argv[3], nullptr, 16);
    if (want != checksum) {
      std::fprintf(stderr, "checksum %08x, expected %08lx\n", checksum, want);
      return 1;
    }
  }
  return 0;
}
