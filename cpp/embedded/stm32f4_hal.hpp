// The little hardware the processor-in-the-loop firmware uses on an
// STM32F405/407, by register: USART1 as the link to the host (polled, no
// interrupts) and TIM2 as a free-running counter around each control step.
// On the e-puck2 these are the calls to replace with the robot's own
// (docs/controller.md, "On the robot").
#pragma once

#include <cstdint>

namespace evite::embedded {

namespace reg {
inline volatile std::uint32_t& at(std::uint32_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }
// RM0090 (STM32F405/407 reference manual), memory map and register maps
inline constexpr std::uint32_t kRccApb1Enr = 0x40023840u;  ///< bit 0: TIM2EN
inline constexpr std::uint32_t kRccApb2Enr = 0x40023844u;  ///< bit 4: USART1EN
inline constexpr std::uint32_t kUsart1 = 0x40011000u;
inline constexpr std::uint32_t kUsartSr = 0x00u, kUsartDr = 0x04u, kUsartBrr = 0x08u, kUsartCr1 = 0x0Cu;
inline constexpr std::uint32_t kSrRxne = 1u << 5, kSrTxe = 1u << 7;
inline constexpr std::uint32_t kCr1Ue = 1u << 13, kCr1Te = 1u << 3, kCr1Re = 1u << 2;
inline constexpr std::uint32_t kTim2 = 0x40000000u;
inline constexpr std::uint32_t kTimCr1 = 0x00u, kTimCnt = 0x24u, kTimPsc = 0x28u, kTimArr = 0x2Cu;
}  // namespace reg

/// USART1 at 115200 baud from an 84 MHz APB2 clock (BRR = 84e6 / 115200),
/// transmitter and receiver on. (QEMU ignores the clock and the baud rate.)
inline void link_init() {
  reg::at(reg::kRccApb2Enr) |= 1u << 4;
  reg::at(reg::kUsart1 + reg::kUsartBrr) = 729u;
  reg::at(reg::kUsart1 + reg::kUsartCr1) = reg::kCr1Ue | reg::kCr1Te | reg::kCr1Re;
}

/// Waits for one byte from the host.
inline char link_read() {
  while ((reg::at(reg::kUsart1 + reg::kUsartSr) & reg::kSrRxne) == 0u) {
  }
  return static_cast<char>(reg::at(reg::kUsart1 + reg::kUsartDr) & 0xFFu);
}

/// Sends a NUL-terminated string to the host.
inline void link_write(const char* s) {
  for (; *s; ++s) {
    while ((reg::at(reg::kUsart1 + reg::kUsartSr) & reg::kSrTxe) == 0u) {
    }
    reg::at(reg::kUsart1 + reg::kUsartDr) = static_cast<std::uint8_t>(*s);
  }
}

/// TIM2 counting up from 0 with no prescaler, wrapping at 2^32.
inline void ticks_init() {
  reg::at(reg::kRccApb1Enr) |= 1u << 0;
  reg::at(reg::kTim2 + reg::kTimPsc) = 0u;
  reg::at(reg::kTim2 + reg::kTimArr) = 0xFFFFFFFFu;
  reg::at(reg::kTim2 + reg::kTimCr1) = 1u;
}

/// The counter now.
inline std::uint32_t ticks() { return reg::at(reg::kTim2 + reg::kTimCnt); }

}  // namespace evite::embedded
