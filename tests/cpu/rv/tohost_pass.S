/* The smallest riscv-tests-style program: adds two numbers and reports through tohost
 * (1 = pass, (n << 1) | 1 = fail with code n). */
  .section .text.init, "ax"
  .globl _start
_start:
  li a0, 40
  addi a0, a0, 2
  li a1, 42
  bne a0, a1, fail
  li t0, 1
  la t1, tohost
  sw t0, 0(t1)
1:j 1b
fail:
  li t0, 7
  la t1, tohost
  sw t0, 0(t1)
2:j 2b

  .section .tohost, "aw", @progbits
  .balign 64
  .globl tohost
tohost: .dword 0
  .globl fromhost
fromhost: .dword 0
