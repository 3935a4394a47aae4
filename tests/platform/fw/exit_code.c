/* Firmware test: exits with CODE (a -D option; one ELF per code). gleanmer-vp passes 0..119
 * through; any other code must become process exit 127, never 0 or a signal-like 128 and above. */
int main(void) {
  return CODE;
}
