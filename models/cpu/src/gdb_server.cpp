#include "gleanmer/cpu/gdb_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace gleanmer::cpu {

namespace {

constexpr const char* kHex = "0123456789abcdef";

std::string hexByte(std::uint8_t b) {
  return {kHex[b >> 4], kHex[b & 15]};
}

std::string hexWordLe(std::uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i)
    s += hexByte(static_cast<std::uint8_t>(v >> (8 * i)));
  return s;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Parses a hex number at s[pos...] up to a non-hex character; false if there is none.
bool parseHex(const std::string& s, std::size_t& pos, std::uint64_t& value) {
  const std::size_t start = pos;
  value = 0;
  while (pos < s.size() && hexDigit(s[pos]) >= 0 && pos - start < 16) {
    value = (value << 4) | static_cast<std::uint64_t>(hexDigit(s[pos]));
    ++pos;
  }
  return pos > start;
}

bool parseHexBytes(const std::string& s, std::size_t pos, std::vector<std::uint8_t>& out) {
  if ((s.size() - pos) % 2 != 0) return false;
  for (; pos + 1 < s.size(); pos += 2) {
    const int hi = hexDigit(s[pos]);
    const int lo = hexDigit(s[pos + 1]);
    if (hi < 0 || lo < 0) return false;
    out.push_back(static_cast<std::uint8_t>((hi << 4) | lo));
  }
  return true;
}

bool parseWordLe(const std::string& s, std::size_t pos, std::uint32_t& value) {
  std::vector<std::uint8_t> bytes;
  if (!parseHexBytes(s.substr(pos, 8), 0, bytes) || bytes.size() != 4) return false;
  value = static_cast<std::uint32_t>(bytes[0]) | (static_cast<std::uint32_t>(bytes[1]) << 8) |
          (static_cast<std::uint32_t>(bytes[2]) << 16) |
          (static_cast<std::uint32_t>(bytes[3]) << 24);
  return true;
}

constexpr const char* kAbiNames[32] = {"zero", "ra", "sp",  "gp",  "tp", "t0", "t1", "t2",
                                       "fp",   "s1", "a0",  "a1",  "a2", "a3", "a4", "a5",
                                       "a6",   "a7", "s2",  "s3",  "s4", "s5", "s6", "s7",
                                       "s8",   "s9", "s10", "s11", "t3", "t4", "t5", "t6"};

struct CsrName {
  unsigned number;
  const char* name;
};
constexpr CsrName kCsrs[] = {{0x300, "mstatus"},   {0x301, "misa"},     {0x304, "mie"},
                             {0x305, "mtvec"},     {0x340, "mscratch"}, {0x341, "mepc"},
                             {0x342, "mcause"},    {0x343, "mtval"},    {0x344, "mip"},
                             {0xB00, "mcycle"},    {0xB02, "minstret"}, {0xB80, "mcycleh"},
                             {0xB82, "minstreth"}, {0xF14, "mhartid"}};

}  // namespace

GdbServer::GdbServer(int port) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("gdb: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (port < 0 || port > 65535 ||
      ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const std::string err = std::strerror(errno);
    ::close(listen_fd_);
    throw std::runtime_error("gdb: cannot listen on port " + std::to_string(port) + ": " + err);
  }
  if (::listen(listen_fd_, 1) != 0) {
    const std::string err = std::strerror(errno);
    ::close(listen_fd_);
    throw std::runtime_error("gdb: listen: " + err);
  }
  socklen_t len = sizeof(addr);
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

GdbServer::~GdbServer() {
  close();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void GdbServer::close() {
  if (client_ >= 0) ::close(client_);
  client_ = -1;
}

void GdbServer::waitForConnection() {
  close();
  for (;;) {
    client_ = ::accept(listen_fd_, nullptr, nullptr);
    if (client_ >= 0) break;
    if (errno != EINTR)
      throw std::runtime_error(std::string("gdb: accept: ") + std::strerror(errno));
  }
  const int one = 1;
  ::setsockopt(client_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  no_ack_ = false;
  interrupt_pending_ = false;
  rx_.clear();
}

bool GdbServer::readByte(char& c) {
  if (client_ < 0) return false;
  if (rx_.empty()) {
    char buf[4096];
    ssize_t n;
    do {
      n = ::recv(client_, buf, sizeof(buf), 0);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) {
      close();
      return false;
    }
    rx_.append(buf, static_cast<std::size_t>(n));
  }
  c = rx_.front();
  rx_.erase(0, 1);
  return true;
}

bool GdbServer::readPacket(std::string& payload) {
  char c;
  for (;;) {
    if (!readByte(c)) return false;
    if (c == 0x03) {
      interrupt_pending_ = true;
      continue;
    }
    if (c != '$') continue;  // acks and noise between packets
    payload.clear();
    for (;;) {
      if (!readByte(c)) return false;
      if (c == '#') break;
      payload += c;
    }
    char h, l;
    if (!readByte(h) || !readByte(l)) return false;
    unsigned sum = 0;
    for (const char ch : payload)
      sum += static_cast<unsigned char>(ch);
    const int expected = (hexDigit(h) << 4) | hexDigit(l);
    if (hexDigit(h) < 0 || hexDigit(l) < 0 || static_cast<int>(sum & 0xFF) != expected) {
      if (!no_ack_) ::send(client_, "-", 1, MSG_NOSIGNAL);
      continue;
    }
    if (!no_ack_) ::send(client_, "+", 1, MSG_NOSIGNAL);
    return true;
  }
}

bool GdbServer::sendPacket(const std::string& payload) {
  if (client_ < 0) return false;
  unsigned sum = 0;
  for (const char ch : payload)
    sum += static_cast<unsigned char>(ch);
  const std::string frame = "$" + payload + "#" + hexByte(static_cast<std::uint8_t>(sum & 0xFF));
  for (int attempt = 0; attempt < 8; ++attempt) {
    std::size_t sent = 0;
    while (sent < frame.size()) {
      const ssize_t n = ::send(client_, frame.data() + sent, frame.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        close();
        return false;
      }
      sent += static_cast<std::size_t>(n);
    }
    if (no_ack_) return true;
    char c;
    for (;;) {
      if (!readByte(c)) return false;
      if (c == '+') return true;
      if (c == '-') break;  // resend
      if (c == 0x03) {
        interrupt_pending_ = true;
        continue;
      }
      if (c == '$') {  // a new packet without ack: keep it for readPacket
        rx_.insert(rx_.begin(), c);
        return true;
      }
    }
  }
  return false;
}

bool GdbServer::interruptRequested() {
  if (client_ < 0) return true;  // the debugger went away: stop and let serve() report kKill
  pollfd p{client_, POLLIN, 0};
  while (::poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR))) {
    char buf[256];
    const ssize_t n = ::recv(client_, buf, sizeof(buf), MSG_DONTWAIT);
    if (n <= 0) {
      close();
      return true;
    }
    rx_.append(buf, static_cast<std::size_t>(n));
  }
  const auto pos = rx_.find('\x03');
  if (pos != std::string::npos) {
    rx_.erase(pos, 1);
    interrupt_pending_ = true;
  }
  const bool r = interrupt_pending_;
  interrupt_pending_ = false;
  return r;
}

void GdbServer::reportStop(int signal, bool software_breakpoint) {
  // snprintf: GCC 12 reports a false -Wrestrict for short std::string concatenations here.
  char buf[32];
  std::snprintf(buf, sizeof(buf), "T%02x%s", static_cast<unsigned>(signal) & 0xFFu,
                software_breakpoint ? "swbreak:;" : "");
  last_stop_ = buf;
  sendPacket(last_stop_);
}

void GdbServer::reportWatchpoint(const WatchHit& hit) {
  const char* kind = hit.kind == WatchKind::kWrite  ? "watch"
                     : hit.kind == WatchKind::kRead ? "rwatch"
                                                    : "awatch";
  char buf[48];
  std::snprintf(buf, sizeof(buf), "T%02x%s:%x;", static_cast<unsigned>(kGdbSigTrap), kind,
                static_cast<unsigned>(hit.address));
  last_stop_ = buf;
  sendPacket(last_stop_);
}

void GdbServer::reportExit(int code) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "W%02x", static_cast<unsigned>(code) & 0xFFu);
  sendPacket(buf);
  close();
}

std::string GdbServer::targetXml() const {
  std::string x =
      "<?xml version=\"1.0\"?><!DOCTYPE target SYSTEM \"gdb-target.dtd\">"
      "<target version=\"1.0\"><architecture>riscv:rv32</architecture>"
      "<feature name=\"org.gnu.gdb.riscv.cpu\">";
  for (unsigned i = 0; i < 32; ++i) {
    const char* type = (i == 1) ? "code_ptr" : (i == 2 || i == 8) ? "data_ptr" : "int";
    x += "<reg name=\"" + std::string(kAbiNames[i]) + "\" bitsize=\"32\" type=\"" + type +
         "\" regnum=\"" + std::to_string(i) + "\"/>";
  }
  x += "<reg name=\"pc\" bitsize=\"32\" type=\"code_ptr\" regnum=\"32\"/></feature>";
  x += "<feature name=\"org.gnu.gdb.riscv.csr\">";
  for (const CsrName& c : kCsrs) {
    x += "<reg name=\"" + std::string(c.name) + "\" bitsize=\"32\" type=\"int\" regnum=\"" +
         std::to_string(65 + c.number) + "\" group=\"csr\"/>";
  }
  x += "</feature></target>";
  return x;
}

GdbAction GdbServer::serve(GdbTarget& target, bool& has_resume_addr, std::uint32_t& resume_addr) {
  has_resume_addr = false;
  std::string packet;
  while (readPacket(packet)) {
    bool resume = false;
    GdbAction action = GdbAction::kContinue;
    const std::string reply = handle(target, packet, resume, action, has_resume_addr, resume_addr);
    if (action == GdbAction::kKill) return GdbAction::kKill;
    if (resume) {
      interrupt_pending_ = false;
      return action;
    }
    sendPacket(reply);
    if (packet == "QStartNoAckMode") no_ack_ = true;
    if (action == GdbAction::kDetach) {
      close();
      return GdbAction::kDetach;
    }
  }
  return GdbAction::kKill;  // connection closed
}

std::string GdbServer::handle(GdbTarget& target, const std::string& p, bool& resume,
                              GdbAction& action, bool& has_addr, std::uint32_t& addr) {
  if (p.empty()) return "";
  std::size_t pos = 1;
  std::uint64_t a = 0;
  std::uint64_t n = 0;
  switch (p[0]) {
    case '?':
      return last_stop_;
    case 'g': {
      std::string out;
      for (unsigned r = 0; r <= 32; ++r) {
        std::uint32_t v = 0;
        if (!target.readRegister(r, v)) return "E01";
        out += hexWordLe(v);
      }
      return out;
    }
    case 'G': {
      for (unsigned r = 0; r <= 32 && 1 + r * 8 + 8 <= p.size(); ++r) {
        std::uint32_t v = 0;
        if (!parseWordLe(p, 1 + r * 8, v)) return "E01";
        target.writeRegister(r, v);
      }
      return "OK";
    }
    case 'p': {
      std::uint32_t v = 0;
      if (!parseHex(p, pos, a) || !target.readRegister(static_cast<unsigned>(a), v)) return "E01";
      return hexWordLe(v);
    }
    case 'P': {
      std::uint32_t v = 0;
      if (!parseHex(p, pos, a) || pos >= p.size() || p[pos] != '=' || !parseWordLe(p, pos + 1, v) ||
          !target.writeRegister(static_cast<unsigned>(a), v)) {
        return "E01";
      }
      return "OK";
    }
    case 'm': {
      if (!parseHex(p, pos, a) || pos >= p.size() || p[pos] != ',' || !parseHex(p, ++pos, n) ||
          n > 0x10000) {
        return "E01";
      }
      std::vector<std::uint8_t> buf(n);
      const std::size_t got = target.readMemory(static_cast<std::uint32_t>(a), buf.data(), n);
      if (got == 0 && n != 0) return "E01";
      std::string out;
      for (std::size_t i = 0; i < got; ++i)
        out += hexByte(buf[i]);
      return out;
    }
    case 'M': {
      std::vector<std::uint8_t> bytes;
      if (!parseHex(p, pos, a) || pos >= p.size() || p[pos] != ',' || !parseHex(p, ++pos, n) ||
          pos >= p.size() || p[pos] != ':' || !parseHexBytes(p, pos + 1, bytes) ||
          bytes.size() != n) {
        return "E01";
      }
      if (target.writeMemory(static_cast<std::uint32_t>(a), bytes.data(), n) != n) return "E01";
      return "OK";
    }
    case 'X': {  // binary write: '}' escapes the next byte (xor 0x20)
      if (!parseHex(p, pos, a) || pos >= p.size() || p[pos] != ',' || !parseHex(p, ++pos, n) ||
          pos >= p.size() || p[pos] != ':') {
        return "E01";
      }
      std::vector<std::uint8_t> bytes;
      for (++pos; pos < p.size(); ++pos) {
        std::uint8_t b = static_cast<std::uint8_t>(p[pos]);
        if (b == '}' && pos + 1 < p.size()) b = static_cast<std::uint8_t>(p[++pos]) ^ 0x20u;
        bytes.push_back(b);
      }
      if (bytes.size() != n) return "E01";
      if (n != 0 && target.writeMemory(static_cast<std::uint32_t>(a), bytes.data(), n) != n) {
        return "E01";
      }
      return "OK";
    }
    case 'c':
    case 's':
      if (parseHex(p, pos, a)) {
        has_addr = true;
        addr = static_cast<std::uint32_t>(a);
      }
      resume = true;
      action = p[0] == 'c' ? GdbAction::kContinue : GdbAction::kStep;
      return "";
    case 'Z':
    case 'z': {
      if (p.size() < 3 || p[1] < '0' || p[1] > '4' || p[2] != ',') return "";
      pos = 3;
      if (!parseHex(p, pos, a) || pos >= p.size() || p[pos] != ',' || !parseHex(p, ++pos, n)) {
        return "E01";
      }
      const bool insert = p[0] == 'Z';
      if (p[1] <= '1') {  // software or hardware breakpoint: both are the hart's breakpoints
        target.setBreakpoint(static_cast<std::uint32_t>(a), insert);
        return "OK";
      }
      const WatchKind kind = p[1] == '2'   ? WatchKind::kWrite
                             : p[1] == '3' ? WatchKind::kRead
                                           : WatchKind::kAccess;
      if (n == 0 || n > 0x10000) return "E01";
      return target.setWatchpoint(kind, static_cast<std::uint32_t>(a),
                                  static_cast<std::uint32_t>(n), insert)
                 ? "OK"
                 : "E01";
    }
    case 'k':
      action = GdbAction::kKill;
      return "";
    case 'D':
      action = GdbAction::kDetach;
      return "OK";
    case 'H':
      return "OK";
    case 'T':
      return "OK";  // thread alive
    default:
      break;
  }
  if (p.rfind("vKill", 0) == 0) {
    sendPacket("OK");
    action = GdbAction::kKill;
    return "";
  }
  if (p.rfind("qSupported", 0) == 0) {
    return "PacketSize=4000;qXfer:features:read+;swbreak+;QStartNoAckMode+";
  }
  if (p == "QStartNoAckMode") return "OK";
  if (p == "qAttached") return "1";
  if (p == "qC") return "QC1";
  if (p == "qfThreadInfo") return "m1";
  if (p == "qsThreadInfo") return "l";
  if (p.rfind("qSymbol", 0) == 0) return "OK";
  const std::string xfer = "qXfer:features:read:target.xml:";
  if (p.rfind(xfer, 0) == 0) {
    pos = xfer.size();
    if (!parseHex(p, pos, a) || pos >= p.size() || p[pos] != ',' || !parseHex(p, ++pos, n)) {
      return "E01";
    }
    const std::string xml = targetXml();
    if (a >= xml.size()) return "l";
    const std::string chunk = xml.substr(a, n);
    return (a + chunk.size() >= xml.size() ? "l" : "m") + chunk;
  }
  if (p.rfind("qRcmd,", 0) == 0) {
    std::vector<std::uint8_t> cmd;
    parseHexBytes(p, 6, cmd);
    const std::string command(cmd.begin(), cmd.end());
    const std::string text = target.monitor(command);
    if (text.empty()) return "OK";
    std::string out;
    for (const char ch : text)
      out += hexByte(static_cast<std::uint8_t>(ch));
    return out;
  }
  return "";
}

}  // namespace gleanmer::cpu
