/* QEMU mps2-an500 (Cortex-M7): code RAM at 0 (4 MiB, loaded by -kernel), data RAM at
   0x20000000 (4 MiB). The images use far less; the OpenCR budgets are checked on its own
   scripts. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)
_estack = ORIGIN(RAM) + LENGTH(RAM);
_stack_size = 8K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > CODE
  .text : {
    *(.text*)
    *(.rodata*)
    KEEP(*(.init))
    KEEP(*(.fini))
  } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  .init_array : {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE
  _sidata = LOADADDR(.data);
  .data : ALIGN(4) {
    _sdata = .;
    *(.data*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > CODE
  .bss (NOLOAD) : ALIGN(4) {
    _sbss = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM
  ASSERT(_ebss + _stack_size <= _estack, "RAM overflow: no room for the stack")
}
