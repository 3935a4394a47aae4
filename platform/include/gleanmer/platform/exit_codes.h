#pragma once
// Process exit codes of gleanmer-vp (docs/architecture.md, "Running firmware"; the map is
// docs/decisions/0064-runaway-firmware.md). Failure and success never share a code, and no code
// is 128 or above (what a shell reports for a signal).
//   0..119  the firmware's exit code (sim-control EXIT or tohost), passed through unchanged
//   120     bad input: command line (CLI11 errors too), configuration, ELF file (one-line
//           message on stderr); every Gleanmer tool uses 120 for bad input
//   121     --max-cycles (or sim.max_cycles) or the default cycle budget reached before the
//           firmware exited (sim.budget_cycles_per_frame)
//   122     --max-seconds (or sim.max_seconds) of host time elapsed
//   123     fatal simulation error (CPU fatal stop, SystemC error, simulation ended with no exit)
//           or an output file (VCD, bus trace, summary, report, map) could not be written
//   124     the debugger detached or killed the program
//   125     host link fault: the host's watchdog fired (the firmware or the accelerator never took
//           a frame) or an input frame could not be read
//   126     runaway firmware: the CPU's trap-loop / trap-storm detector stopped it
//   127     the firmware exited with a code outside 0..119 (negative, 120 or above, e.g. the
//           runtime's 128 + mcause for an unexpected trap); the summary line shows the code
namespace gleanmer::platform {

inline constexpr int kExitBadInput = 120;
inline constexpr int kExitMaxCycles = 121;
inline constexpr int kExitMaxSeconds = 122;
inline constexpr int kExitFatal = 123;
inline constexpr int kExitGdbDetach = 124;
inline constexpr int kExitHostLink = 125;
inline constexpr int kExitRunaway = 126;
inline constexpr int kExitFirmwareCodeOutOfRange = 127;
// Firmware exit codes 0..kMaxPassThroughExitCode become the process exit code.
inline constexpr int kMaxPassThroughExitCode = 119;

}  // namespace gleanmer::platform
