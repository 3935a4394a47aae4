// The GDB remote stub at the protocol level (what a batch gdb session cannot script): Ctrl-C
// interrupts a running program, registers and memory can be read and written, software
// breakpoints stop before the instruction, single steps advance one instruction, kill ends the
// run. A raw RSP client talks to gleanmer-cpu-tb --gdb 0 running bad_loop.elf (an endless loop).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "firmware_host.h"
#include "gleanmer/cpu/elf_loader.h"

namespace {

class RspClient {
 public:
  explicit RspClient(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~RspClient() { ::close(fd_); }
  bool connected() const { return connected_; }

  void sendRaw(const std::string& bytes) { ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL); }
  void send(const std::string& payload) {
    unsigned sum = 0;
    for (const char c : payload)
      sum += static_cast<unsigned char>(c);
    char cs[8];
    std::snprintf(cs, sizeof(cs), "#%02x", sum & 0xFFu);
    sendRaw(std::string("$") + payload + cs);
  }
  // The next packet's payload (acks are skipped; the packet is acknowledged).
  std::string receive() {
    std::string payload;
    char c = 0;
    do {
      if (!readByte(c)) return "<closed>";
    } while (c != '$');
    while (readByte(c) && c != '#')
      payload += c;
    char cs[2];
    readByte(cs[0]);
    readByte(cs[1]);
    sendRaw("+");
    return payload;
  }
  std::string transact(const std::string& payload) {
    send(payload);
    return receive();
  }

 private:
  bool readByte(char& c) { return ::recv(fd_, &c, 1, 0) == 1; }
  int fd_ = -1;
  bool connected_ = false;
};

std::uint32_t wordLe(const std::string& hex, std::size_t at = 0) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i)
    v = (v << 8) | std::stoul(hex.substr(at + 2 * static_cast<std::size_t>(i), 2), nullptr, 16);
  return v;
}

std::string hexLe(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%02x%02x%02x%02x", v & 0xFF, (v >> 8) & 0xFF, (v >> 16) & 0xFF,
                v >> 24);
  return buf;
}

TEST(GdbProtocol, InterruptRegistersMemoryBreakpointsStepAndKill) {
  const std::string elf = gleanmer::firmware_test::firmwarePath("bad_loop");
  const auto image = gleanmer::cpu::readElf(elf);
  const auto main_addr = image.symbol("main");
  ASSERT_TRUE(main_addr.has_value());
  const std::string cmd = std::string(GLEANMER_CPU_TB) + " --elf " + elf +
                          " --gdb 0 --quiet --max-seconds 60 2>/dev/null";
  FILE* tb = ::popen(cmd.c_str(), "r");
  ASSERT_NE(tb, nullptr);
  int port = -1;
  std::array<char, 256> line{};
  while (port < 0 && std::fgets(line.data(), static_cast<int>(line.size()), tb) != nullptr) {
    std::sscanf(line.data(), "gdb: listening on port %d", &port);
  }
  ASSERT_GT(port, 0);
  {
    RspClient gdb(port);
    ASSERT_TRUE(gdb.connected());
    EXPECT_EQ(gdb.transact("qSupported:swbreak+"),
              "PacketSize=4000;qXfer:features:read+;swbreak+;QStartNoAckMode+");
    EXPECT_EQ(gdb.transact("?"), "S05");
    const std::string regs = gdb.transact("g");
    ASSERT_EQ(regs.size(), 33u * 8u);
    EXPECT_EQ(wordLe(regs, 32 * 8), image.entry);  // pc at reset
    EXPECT_EQ(wordLe(regs, 0), 0u);                // x0
    // Registers and CSRs through p/P (gdb numbers CSRs 65 + n).
    EXPECT_EQ(gdb.transact(std::string("P5=") + hexLe(0xdeadbeef)), "OK");
    EXPECT_EQ(gdb.transact("p5"), hexLe(0xdeadbeef));
    EXPECT_EQ(gdb.transact("p1000"), "E01");  // not a register
    char misa_reg[16];
    std::snprintf(misa_reg, sizeof(misa_reg), "p%x", 65 + 0x301);
    EXPECT_EQ(gdb.transact(misa_reg), hexLe(0x40001104u));
    // Memory: read the first instruction, write and read back a word of RAM.
    EXPECT_EQ(gdb.transact("m0,4").size(), 8u);
    EXPECT_EQ(gdb.transact("M7000,4:78563412"), "OK");
    EXPECT_EQ(gdb.transact("m7000,4"), "78563412");
    EXPECT_EQ(gdb.transact("m40000000,4"), "E01");  // unmapped
    // X: binary write, '}' escaping the next byte xor 0x20 ('}' itself and '#' here).
    EXPECT_EQ(gdb.transact("X7004,0:"), "OK");  // gdb's probe for X support
    EXPECT_EQ(gdb.transact(std::string("X7004,4:}]}\x03\x01\x02")), "OK");
    EXPECT_EQ(gdb.transact("m7004,4"), "7d230102");
    EXPECT_EQ(gdb.transact("X7004,2:\x01"), "E01");  // fewer bytes than the length
    // Watchpoints: inserted and removed; removing one that is not there is an error.
    EXPECT_EQ(gdb.transact("Z2,7000,4"), "OK");
    EXPECT_EQ(gdb.transact("z2,7000,4"), "OK");
    EXPECT_EQ(gdb.transact("z3,7000,4"), "E01");
    EXPECT_EQ(gdb.transact("Z4,7000,0"), "E01");  // empty range
    EXPECT_EQ(gdb.transact("Z5,7000,4"), "");     // not a breakpoint type
    const std::string xml = gdb.transact("qXfer:features:read:target.xml:0,fff");
    EXPECT_EQ(xml.rfind("l<?xml", 0), 0u);
    EXPECT_NE(xml.find("riscv:rv32"), std::string::npos);
    // Single step from reset: one instruction (the 4-byte auipc of `la gp`).
    EXPECT_EQ(gdb.transact("s"), "T05");
    EXPECT_EQ(wordLe(gdb.transact("p20")), image.entry + 4);
    // Software breakpoint at main: continue stops there, before executing it.
    char z0[64];
    std::snprintf(z0, sizeof(z0), "Z0,%x,2", *main_addr);
    EXPECT_EQ(gdb.transact(z0), "OK");
    EXPECT_EQ(gdb.transact("c"), "T05swbreak:;");
    EXPECT_EQ(wordLe(gdb.transact("p20")), *main_addr);
    // Still there when continuing with the breakpoint in place: main is `j .`, so the resume
    // executes the jump once (over the breakpoint) and stops at it again.
    EXPECT_EQ(gdb.transact("c"), "T05swbreak:;");
    z0[0] = 'z';
    EXPECT_EQ(gdb.transact(z0), "OK");
    // Continue into the endless loop, then Ctrl-C.
    gdb.send("c");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    gdb.sendRaw("\x03");
    EXPECT_EQ(gdb.receive(), "T02");
    EXPECT_EQ(gdb.transact("?"), "T02");
    gdb.send("k");
  }
  while (std::fgets(line.data(), static_cast<int>(line.size()), tb) != nullptr) {
  }  // drain the test bench's output until it exits
  const int status = ::pclose(tb);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 124);  // debugger kill
}

// Ctrl-C also reaches a CPU asleep in WFI with nothing to wake it (it polls the debugger while
// it sleeps, without changing simulated time).
TEST(GdbProtocol, InterruptsACpuAsleepInWfi) {
  const std::string elf = gleanmer::firmware_test::firmwarePath("bad_sleep");
  const std::string cmd = std::string(GLEANMER_CPU_TB) + " --elf " + elf +
                          " --gdb 0 --quiet --max-seconds 60 2>/dev/null";
  FILE* tb = ::popen(cmd.c_str(), "r");
  ASSERT_NE(tb, nullptr);
  int port = -1;
  std::array<char, 256> line{};
  while (port < 0 && std::fgets(line.data(), static_cast<int>(line.size()), tb) != nullptr) {
    std::sscanf(line.data(), "gdb: listening on port %d", &port);
  }
  ASSERT_GT(port, 0);
  {
    RspClient gdb(port);
    ASSERT_TRUE(gdb.connected());
    EXPECT_EQ(gdb.transact("?"), "S05");
    gdb.send("c");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    gdb.sendRaw("\x03");
    EXPECT_EQ(gdb.receive(), "T02");
    char mie_reg[16];
    std::snprintf(mie_reg, sizeof(mie_reg), "p%x", 65 + 0x304);
    EXPECT_EQ(wordLe(gdb.transact(mie_reg)), 0u);  // the firmware disabled every interrupt
    gdb.send("k");
  }
  while (std::fgets(line.data(), static_cast<int>(line.size()), tb) != nullptr) {
  }
  const int status = ::pclose(tb);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 124);
}

}  // namespace
