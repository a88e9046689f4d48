/* Sections of the processor-in-the-loop firmware on an STM32F405/407,
   included by a script that defines the memory regions FLASH, TABLE_A,
   TABLE_B, RAM (the 128 KB SRAM) and CCM (the 64 KB core-coupled RAM).
   The program and its initial data sit in FLASH; the two table slots are
   never written by the link, only by an upload; .ccm_bss (zeroed at start)
   holds what the program places in CCM; everything else is in RAM, with
   the stack at its top. A region that overflows fails the link. */
ENTRY(Reset_Handler)

_stack_size = 16K;
_estack = ORIGIN(RAM) + LENGTH(RAM);
_table_a_start = ORIGIN(TABLE_A);
_table_a_end = ORIGIN(TABLE_A) + LENGTH(TABLE_A);
_table_b_start = ORIGIN(TABLE_B);
_table_b_end = ORIGIN(TABLE_B) + LENGTH(TABLE_B);

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text : {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .preinit_array : {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array : {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH

  _sidata = LOADADDR(.data);
  .data : {
    . = ALIGN(4);
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : {
    . = ALIGN(4);
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  .ccm_bss (NOLOAD) : {
    . = ALIGN(4);
    _sccm_bss = .;
    *(.ccm_bss .ccm_bss.*)
    . = ALIGN(4);
    _eccm_bss = .;
  } > CCM

  ASSERT(_ebss + _stack_size <= _estack, "bss and stack do not fit in RAM")
}
