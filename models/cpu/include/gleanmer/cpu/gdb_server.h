#pragma once
// GdbServer: a GDB remote serial protocol stub over TCP (kernel-free; CpuCore drives it from its
// SC_THREAD, so the whole simulation is frozen while the debugger holds the target).
//
// Supported: ? g G p P m M X (binary write) c s (optional
// address), Z0/z0 software breakpoints (Z1/z1 hardware breakpoints are the same), Z2-Z4/z2-z4
// write/read/access watchpoints (stop reply T05watch/rwatch/awatch:ADDR;), Ctrl-C (0x03) while
// running, k / vKill, D (detach), qSupported (PacketSize, qXfer:features:read+, swbreak+),
// qXfer target.xml (riscv:rv32 with x0-x31, pc and the machine CSRs at gdb's CSR numbering
// 65 + csr), qAttached, thread queries, QStartNoAckMode, monitor (qRcmd: GdbTarget::monitor).
// Everything else answers the empty (unsupported) packet, as the protocol asks.

#include <cstddef>
#include <cstdint>
#include <string>

#include "gleanmer/cpu/hart.h"

namespace gleanmer::cpu {

// The machine the stub controls. Register numbers are gdb's for riscv: 0-31 x0-x31, 32 pc,
// 65 + n the CSR n.
class GdbTarget {
 public:
  virtual ~GdbTarget() = default;
  virtual bool readRegister(unsigned regno, std::uint32_t& value) = 0;
  virtual bool writeRegister(unsigned regno, std::uint32_t value) = 0;
  virtual std::size_t readMemory(std::uint32_t addr, std::uint8_t* data, std::size_t len) = 0;
  virtual std::size_t writeMemory(std::uint32_t addr, const std::uint8_t* data,
                                  std::size_t len) = 0;
  virtual void setBreakpoint(std::uint32_t addr, bool insert) = 0;
  // False if the watchpoint cannot be inserted (or, on removal, was not there).
  virtual bool setWatchpoint(WatchKind kind, std::uint32_t addr, std::uint32_t len,
                             bool insert) = 0;
  // A `monitor` command line; returns the text to print (ending in a newline).
  virtual std::string monitor(const std::string& command) = 0;
};

enum class GdbAction { kContinue, kStep, kKill, kDetach };

// Stop signals reported to gdb.
inline constexpr int kGdbSigInt = 2;
inline constexpr int kGdbSigIll = 4;
inline constexpr int kGdbSigTrap = 5;
inline constexpr int kGdbSigSegv = 11;

class GdbServer {
 public:
  // Listens on 127.0.0.1:port (0 = a free port; see port()). Throws std::runtime_error.
  explicit GdbServer(int port);
  ~GdbServer();
  GdbServer(const GdbServer&) = delete;
  GdbServer& operator=(const GdbServer&) = delete;

  int port() const { return port_; }
  bool connected() const { return client_ >= 0; }
  // Blocks until a debugger connects.
  void waitForConnection();
  // Answers packets until the debugger resumes the target (or kills/detaches, or the
  // connection closes: kKill). The first call reports nothing; the debugger asks with '?'.
  // `resume_addr` is set when c/s carried an address.
  GdbAction serve(GdbTarget& target, bool& has_resume_addr, std::uint32_t& resume_addr);
  // Non-blocking: true if the debugger sent Ctrl-C since the last resume.
  bool interruptRequested();
  // Reports that the target stopped (after c/s): sends a stop reply and remembers it for '?'.
  void reportStop(int signal, bool software_breakpoint = false);
  // Reports a watchpoint stop (SIGTRAP with watch/rwatch/awatch and the data address).
  void reportWatchpoint(const WatchHit& hit);
  // Reports that the program ended with `code`, then closes the connection.
  void reportExit(int code);
  void close();

 private:
  bool sendPacket(const std::string& payload);
  // Reads the next packet payload; false if the connection closed. Ctrl-C bytes received
  // between packets are remembered.
  bool readPacket(std::string& payload);
  bool readByte(char& c);
  std::string handle(GdbTarget& target, const std::string& packet, bool& resume, GdbAction& action,
                     bool& has_addr, std::uint32_t& addr);
  std::string targetXml() const;

  int listen_fd_ = -1;
  int client_ = -1;
  int port_ = 0;
  bool no_ack_ = false;
  bool interrupt_pending_ = false;
  std::string last_stop_ = "S05";
  std::string rx_;  // received, not yet consumed bytes
};

}  // namespace gleanmer::cpu
