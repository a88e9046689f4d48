// Cortex-M4 start-up for the STM32F405/407 (QEMU netduinoplus2, e-puck2):
// vector table, FPU enable, .data copy, .bss (and CCM .ccm_bss) clear, static constructors,
// main, then a semihosting exit with main's status.
#include <cstdint>

#include "semihosting.hpp"

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
// zero-initialised data in the CCM, where a linker script defines it (weak: absent is empty)
extern std::uint32_t _sccm_bss __attribute__((weak)), _eccm_bss __attribute__((weak));
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();

// every fault ends the run with a failure status
[[noreturn]] void Default_Handler() { evite::embedded::semihost_exit(3); }

[[noreturn]] __attribute__((naked, noreturn)) void Reset_Handler();
[[noreturn]] void reset_continue();

// the FPU (coprocessors CP10 and CP11, full access) must be on before any
// float instruction: done in assembly before any compiled code runs
void Reset_Handler() {
  __asm__ volatile(
      "ldr r0, =0xE000ED88\n"  // SCB->CPACR
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b reset_continue\n");
}

void reset_continue() {
  // initialised data from flash, zeroed bss
  const std::uint32_t* src = &_sidata;
  for (std::uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0u;
  for (std::uint32_t* dst = &_sccm_bss; dst < &_eccm_bss;) *dst++ = 0u;
  // static constructors
  for (auto f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (auto f = __init_array_start; f < __init_array_end; ++f) (*f)();
  evite::embedded::semihost_exit(main());
}

using Handler = void (*)();
// the first 16 Cortex-M entries: initial stack, reset, then the system exceptions
__attribute__((section(".isr_vector"), used)) const Handler g_vectors[16] = {
    reinterpret_cast<Handler>(&_estack),
    Reset_Handler,
    Default_Handler,  // NMI
    Default_Handler,  // HardFault
    Default_Handler,  // MemManage
    Default_Handler,  // BusFault
    Default_Handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    Default_Handler,  // SysTick
};
}
