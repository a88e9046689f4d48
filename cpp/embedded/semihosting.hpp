// ARM semihosting calls (ARM DUI 0471, "Semihosting operations") used by
// the firmware under qemu-system-arm -semihosting.
#pragma once

#include <cstdint>

namespace evite::embedded {

inline constexpr int kSysWrite0 = 0x04;  ///< write a NUL-terminated string to the host console
inline constexpr int kSysExit = 0x18;    ///< stop the target; the reason is the argument
inline constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;  ///< exit status 0
inline constexpr std::uint32_t kAdpStoppedRunTimeErrorUnknown = 0x20023;  ///< QEMU exits with status 1

inline int semihost_call(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

inline void semihost_write0(const char* s) { semihost_call(kSysWrite0, s); }

[[noreturn]] inline void semihost_exit(int status) {
  const std::uint32_t reason = status == 0 ? kAdpStoppedApplicationExit : kAdpStoppedRunTimeErrorUnknown;
  semihost_call(kSysExit, reinterpret_cast<const void*>(static_cast<std::uintptr_t>(reason)));
  for (;;) {
  }
}

}  // namespace evite::embedded
