/* Firmware test: an illegal instruction with no trap handler (mtvec stays 0, the reset vector):
 * every trap re-enters the start code, which reaches the same instruction again. The runaway
 * detector must stop it (exit 126) and name main as the function that trapped. */
int main(void) {
  __asm__ volatile(".word 0xffffffff");
  return 0;
}
