/* The e-puck2's STM32F407: 1 MB flash at 0x08000000 (sectors 0-4, 128 KB,
   hold the program; sectors 5-7 and 8-10 the two table slots of
   flash_slots.hpp), 128 KB SRAM at 0x20000000, 64 KB CCM at 0x10000000. */
MEMORY
{
  FLASH   (rx)  : ORIGIN = 0x08000000, LENGTH = 128K
  TABLE_A (r)   : ORIGIN = 0x08020000, LENGTH = 384K
  TABLE_B (r)   : ORIGIN = 0x08080000, LENGTH = 384K
  RAM     (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  CCM     (rw)  : ORIGIN = 0x10000000, LENGTH = 64K
}
INCLUDE stm32f4_pil_sections.ld
