// The little hardware the processor-in-the-loop firmware uses on an
// STM32F405/407, by register: USART1 as the link to the host (received
// bytes go to a ring buffer from its interrupt; the core sleeps in WFI while
// it waits) and TIM2 as a free-running counter around each control step.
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
inline constexpr std::uint32_t kCr1Rxneie = 1u << 5;
inline constexpr std::uint32_t kTim2 = 0x40000000u;
// ARMv7-M system control space
inline constexpr std::uint32_t kScbVtor = 0xE000ED08u;
inline constexpr std::uint32_t kNvicIser0 = 0xE000E100u;
inline constexpr int kUsart1Irq = 37;  ///< RM0090 vector table position of USART1
inline constexpr int kIrqCount = 82;   ///< STM32F405/407 interrupt lines
inline constexpr std::uint32_t kTimCr1 = 0x00u, kTimCnt = 0x24u, kTimPsc = 0x28u, kTimArr = 0x2Cu;
}  // namespace reg

namespace detail {
using Handler = void (*)();
// bytes received and not yet read; the interrupt writes at head, link_read() reads at tail
inline constexpr std::uint32_t kRxBytes = 256;
inline volatile std::uint8_t rx_buffer[kRxBytes];
inline volatile std::uint32_t rx_head = 0, rx_tail = 0;
inline volatile bool rx_overflow = false;
// the vector table in RAM, with USART1's handler (VTOR needs it aligned to its size rounded up to a power of two)
alignas(512) inline Handler ram_vectors[16 + reg::kIrqCount];

inline void usart1_irq() {
  while (reg::at(reg::kUsart1 + reg::kUsartSr) & reg::kSrRxne) {
    const std::uint8_t c = static_cast<std::uint8_t>(reg::at(reg::kUsart1 + reg::kUsartDr) & 0xFFu);
    if (rx_head - rx_tail < kRxBytes) {
      rx_buffer[rx_head % kRxBytes] = c;
      rx_head = rx_head + 1;
    } else {
      rx_overflow = true;
    }
  }
}
}  // namespace detail

/// USART1 at 115200 baud from an 84 MHz APB2 clock (BRR = 84e6 / 115200),
/// transmitter and receiver on, receive interrupt on (its handler put in a
/// copy of the vector table in RAM). QEMU ignores the clock and the baud rate.
inline void link_init() {
  const auto* flash_vectors = reinterpret_cast<const detail::Handler*>(reg::at(reg::kScbVtor));
  for (int k = 0; k < 16; ++k) detail::ram_vectors[k] = flash_vectors[k];
  for (int k = 16; k < 16 + reg::kIrqCount; ++k) detail::ram_vectors[k] = flash_vectors[3];  // HardFault's handler
  detail::ram_vectors[16 + reg::kUsart1Irq] = &detail::usart1_irq;
  reg::at(reg::kScbVtor) = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(detail::ram_vectors));
  __asm__ volatile("dsb\nisb" ::: "memory");
  reg::at(reg::kRccApb2Enr) |= 1u << 4;
  reg::at(reg::kUsart1 + reg::kUsartBrr) = 729u;
  reg::at(reg::kUsart1 + reg::kUsartCr1) = reg::kCr1Ue | reg::kCr1Te | reg::kCr1Re | reg::kCr1Rxneie;
  reg::at(reg::kNvicIser0 + 4u * (reg::kUsart1Irq / 32)) = 1u << (reg::kUsart1Irq % 32);
}

/// Waits for one byte from the host, the core asleep until the next
/// interrupt. False when bytes were lost because the buffer was full.
inline bool link_read(char* c) {
  for (;;) {
    // interrupts masked between the test and WFI, so that a byte arriving in
    // between still wakes the core (WFI wakes on a pending interrupt)
    __asm__ volatile("cpsid i" ::: "memory");
    if (detail::rx_tail != detail::rx_head) {
      *c = static_cast<char>(detail::rx_buffer[detail::rx_tail % detail::kRxBytes]);
      detail::rx_tail = detail::rx_tail + 1;
      const bool lost = detail::rx_overflow;
      detail::rx_overflow = false;
      __asm__ volatile("cpsie i" ::: "memory");
      return !lost;
    }
    __asm__ volatile("wfi\ncpsie i" ::: "memory");
  }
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
