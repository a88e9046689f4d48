// libFuzzer target: arbitrary bytes into the C++ table reader, as they come
// and with their CRC repaired. A file that loads must save back to the very same bytes and drive a few steps; any
// crash, sanitizer report or broken round trip fails the run.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "evite/controller/table_file.hpp"

namespace {
using FuzzController = evite::ctl::Controller<16, 8, 64, 16>;
FuzzController g_ctl(1);
std::uint8_t g_out[evite::ctl::table::layout(16, 8, 8, 2, 64, 16).file_bytes];
}  // namespace

// load, and when loaded check the round trip and a few steps
static void exercise(const std::uint8_t* data, std::size_t size) {
  using evite::ctl::Status;
  const Status s = evite::ctl::load_table(&g_ctl, data, size).status;
  if (evite::ctl::validate_table<FuzzController>(data, size).status != s) __builtin_trap();
  if (s != Status::Ok) return;
  std::size_t n = 0;
  if (evite::ctl::save_table(g_ctl, g_out, sizeof g_out, &n) != Status::Ok) __builtin_trap();
  if (n != size || std::memcmp(g_out, data, size) != 0) __builtin_trap();
  float sensors[8], motor[2];
  for (int t = 0; t < 8; ++t) {
    for (int d = 0; d < 8; ++d) sensors[d] = static_cast<float>((t * 131 + d * 977) % 4096);
    evite::ctl::Decision info;
    if (g_ctl.step(sensors, motor, &info) != Status::Ok) __builtin_trap();
    if (g_ctl.classify_motor(motor) != info.action && !info.used_centre) __builtin_trap();
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  exercise(data, size);
  // the same bytes with a correct CRC in the last four, so that the checks
  // behind the CRC get explored too
  static std::uint8_t fixed[1 << 16];
  if (size >= 8 && size <= sizeof fixed) {
    std::memcpy(fixed, data, size);
    evite::ctl::table::store_u32(fixed + size - 4, evite::ctl::table::crc32(fixed, size - 4));
    exercise(fixed, size);
  }
  return 0;
}
