// The firmware example on a Cortex-M4: the fake hardware prints through
// semihosting. Seed and steps are fixed at build time so that the output
// can be compared with the host build's (firmware_host 2014 500).
#include <cstdint>

#include "firmware.hpp"
#include "semihosting.hpp"

#ifndef EVITE_FIRMWARE_SEED
#define EVITE_FIRMWARE_SEED 2014
#endif
#ifndef EVITE_FIRMWARE_STEPS
#define EVITE_FIRMWARE_STEPS 500
#endif

namespace {
struct SemihostSink {
  void put(const char* s) { evite::embedded::semihost_write0(s); }
};
evite::example::FirmwareController g_learner(0), g_runner(0);
std::uint8_t g_table[evite::example::kTableCapacity];

[[noreturn]] void on_assert(const char* expr, const char*, int) {
  evite::embedded::semihost_write0("assert failed: ");
  evite::embedded::semihost_write0(expr);
  evite::embedded::semihost_write0("\n");
  evite::embedded::semihost_exit(4);
}
}  // namespace

int main() {
  evite::ctl::set_assert_handler(&on_assert);
  SemihostSink out;
  return evite::example::run_firmware(out, g_learner, g_runner, g_table, EVITE_FIRMWARE_SEED, EVITE_FIRMWARE_STEPS);
}
