// Sanitizer defaults, read by the ASan/UBSan runtimes at start-up (so they hold whether a binary
// runs under ctest or by hand). LeakSanitizer is off because it can crash at exit on SystemC's
// QuickThreads stacks; UBSan stops at the first finding so a test fails instead of printing and
// passing. Linked into gleanmer-vp in sanitizer builds and into every test main.
extern "C" {
__attribute__((used)) const char* __asan_default_options() { return "detect_leaks=0"; }
__attribute__((used)) const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}
}
