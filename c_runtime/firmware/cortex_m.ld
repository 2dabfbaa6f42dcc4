/* cortex_m.ld -- memory map of the test images on QEMU's MPS2 boards (AN386: Cortex-M4, AN500: Cortex-M7):
 * code and constants in the ZBT SRAM at 0x0 (standing in for flash), data and stack at 0x20000000.
 * Sizes are those of real parts so that overflows show: 1 MiB flash; RAM __hx_ram_kib KiB (the link passes
 * --defsym=__hx_ram_kib=N: 256 for the Cortex-M4F, a mid-range part, 512 for the Cortex-M7), default 256. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 1024K
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = DEFINED(__hx_ram_kib) ? __hx_ram_kib * 1K : 256K
}
ENTRY(hx_reset_handler)

SECTIONS
{
  .text : {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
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
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM
  _estack = ORIGIN(RAM) + LENGTH(RAM);
}
