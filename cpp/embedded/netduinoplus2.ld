/* The same regions for QEMU 7.2's netduinoplus2 (Debian 12), which models
   the STM32F405's RAM as one 192 KB block at 0x20000000 and nothing at
   0x10000000: the 64 KB CCM region sits at 0x20020000, just above the
   128 KB SRAM, with the robot's size. Every region holds what it holds on
   the robot; only the CCM's address differs. */
MEMORY
{
  FLASH   (rx)  : ORIGIN = 0x08000000, LENGTH = 128K
  TABLE_A (r)   : ORIGIN = 0x08020000, LENGTH = 384K
  TABLE_B (r)   : ORIGIN = 0x08080000, LENGTH = 384K
  RAM     (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  CCM     (rw)  : ORIGIN = 0x20020000, LENGTH = 64K
}
INCLUDE stm32f4_pil_sections.ld
