// Fuzz target: the RV32IMC decoder. Every 32-bit word of the input (and its low halfword) is
// decoded; the result must be self-consistent: register numbers below 32, the length the encoding
// implies, the raw bits kept, and a compressed instruction decoding the same whatever its upper
// halfword holds.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "gleanmer/cpu/decoder.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gleanmer::cpu;
  for (std::size_t off = 0; off + 4 <= size; off += 4) {
    std::uint32_t w;
    std::memcpy(&w, data + off, 4);
    const DecodedInsn d = decode(w);
    check(d.op != Op::kNotDecoded && d.op != Op::kDebugBreak && d.op < Op::kCount);
    check(d.rd < 32 && d.rs1 < 32 && d.rs2 < 32);
    const unsigned len = instructionLength(static_cast<std::uint16_t>(w));
    check(d.len == len);
    if (len == 2) {
      check(d.raw == (w & 0xFFFFu));
      const DecodedInsn low = decode(w & 0xFFFFu);
      const DecodedInsn other = decode((w & 0xFFFFu) | (~w & 0xFFFF0000u));
      check(low.op == d.op && low.rd == d.rd && low.rs1 == d.rs1 && low.rs2 == d.rs2 &&
            low.imm == d.imm);
      check(other.op == d.op && other.imm == d.imm && other.raw == d.raw);
    } else {
      check(d.raw == w);
    }
    (void)opClass(d.op);
  }
  return 0;
}
