#pragma once
// Random sandboxed RV32IMC + Zicsr programs for the differential test of the Hart against QEMU.
//
// An image holds many programs, one after another. Each program starts from a defined state
// (x1..x31 except sp, scratch memory, mscratch/mepc/mcause/mtval, mstatus.MIE/MPIE), runs a
// random body and jumps to a dump routine that stores the state and prints it as one line of hex
// words on an ns16550 UART (THR at kUartBase, as on QEMU's virt machine); after the last program
// the image writes 0x5555 to the sifive_test finisher at kFinisherBase. Both models run the same
// image and their UART lines are compared.
//
// The sandbox: sp (x2) holds the scratch base for the whole run and is never written; loads and
// stores go to the 128-byte scratch region (naturally aligned: misaligned accesses are
// implementation-defined); branches and jumps go forward inside the body; traps (ecall, ebreak,
// illegal instructions) enter a handler that counts them, folds mcause, mtval and mepc into a
// hash and returns past the instruction. CSRs touched: mscratch, mepc (even values only), mcause,
// mtval (read and written), mstatus (MIE written; MIE and MPIE compared). WARL and
// implementation-defined state (misa, mhartid, counters, mtvec, mstatus.MPP, mtval of illegal
// instructions and breakpoints) never reaches the compared state.
//
// Everything is a pure function of (seed, program index): the program with index k is the same
// whether it is generated in a batch or alone (for a traced re-run).

#include <cstdint>
#include <string>
#include <vector>

namespace gleanmer::cpu::differential {

inline constexpr std::uint32_t kImageBase = 0x80000000u;  // RAM on QEMU's virt machine
inline constexpr std::uint32_t kRamSize = 16u << 20;
inline constexpr std::uint32_t kScratchBase = kImageBase + 0x00F00000u;
inline constexpr std::uint32_t kScratchBytes = 128;
inline constexpr std::uint32_t kUartBase = 0x10000000u;
inline constexpr std::uint32_t kFinisherBase = 0x00100000u;
inline constexpr std::uint32_t kFinisherPass = 0x5555u;

// One dumped line: the words below, in order, as 8 hex digits each.
inline constexpr unsigned kRegWords = 31;  // x1..x31
inline constexpr unsigned kCsrWords = 5;   // mscratch, mepc, mcause, mtval, mstatus & kMstatusMask
inline constexpr unsigned kTrapWords = 2;  // trap count, trap hash
inline constexpr unsigned kScratchWords = kScratchBytes / 4;
inline constexpr unsigned kLineWords = kRegWords + kCsrWords + kTrapWords + kScratchWords;
inline constexpr std::uint32_t kMstatusMask = 0x88u;  // MPIE, MIE
// The name of word `i` of a dumped line ("x5", "mepc", "trap count", "scratch[12]").
std::string lineWordName(unsigned i);

struct ProgramSpan {
  std::uint64_t index = 0;  // program index (with the seed, it names the program)
  std::uint32_t start = 0;  // first instruction (its state set-up)
  std::uint32_t body = 0;   // first instruction of the random body
  std::uint32_t end = 0;    // the jump to the dump routine
};

struct TestImage {
  std::uint32_t base = kImageBase;
  std::uint32_t entry = kImageBase;
  std::uint32_t dump = 0;  // the dump routine (traces stop comparing here)
  std::vector<std::uint8_t> bytes;
  std::vector<ProgramSpan> programs;
};

// Programs [first, first + count) of `seed`, in one image.
TestImage generateImage(std::uint64_t seed, std::uint64_t first, std::uint64_t count);

}  // namespace gleanmer::cpu::differential
