/* Like riscv-test-env's p/link.ld: everything at 0x80000000 in one PT_LOAD whose flags are
 * PF_R only (no PF_X), as the current riscv-test-env declares it. Spike and QEMU load it. */
OUTPUT_ARCH("riscv")
ENTRY(_start)

PHDRS {
  text PT_LOAD FLAGS(4);
}

SECTIONS {
  . = 0x80000000;
  .text.init : { *(.text.init) } :text
  . = ALIGN(0x1000);
  .tohost : { *(.tohost) } :text
  . = ALIGN(0x1000);
  .text : { *(.text) } :text
  . = ALIGN(0x1000);
  .data : { *(.data) } :text
  .bss : { *(.bss) } :text
  _end = .;
}
