// The QEMU side of the differential (model_runs.h).
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "model_runs.h"

namespace gleanmer::cpu::differential {

namespace {

// RV32IMC + Zicsr + Zifencei, machine mode only: no A/F/D, no S/U/H modes (so mret leaves MPP = M
// as on the Hart), no MMU.
constexpr const char* kCpu = "rv32,a=off,f=off,d=off,h=off,s=off,u=off,mmu=off";

// Parses `-d cpu` output: " pc       80000000" starts a state, "x5/t0    0000002a" fills it.
std::vector<ArchState> parseCpuLog(const std::string& path, std::uint32_t entry,
                                   std::uint32_t stop_pc) {
  std::vector<ArchState> states;
  std::ifstream f(path);
  std::string line;
  ArchState cur;
  bool have = false, started = false;
  auto finish = [&]() {
    if (!have) return false;
    have = false;
    if (!started && cur.pc != entry) return false;
    started = true;
    states.push_back(cur);
    return cur.pc == stop_pc;
  };
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string name, value;
    while (in >> name >> value) {
      if (name == "pc") {
        if (finish()) return states;
        cur = ArchState{};
        cur.pc = static_cast<std::uint32_t>(std::stoul(value, nullptr, 16));
        have = true;
      } else if (have && name.size() > 2 && name[0] == 'x' && name.find('/') != std::string::npos) {
        const unsigned i = static_cast<unsigned>(std::stoul(name.substr(1)));
        if (i < 32) cur.x[i] = static_cast<std::uint32_t>(std::stoul(value, nullptr, 16));
      }
    }
  }
  finish();
  return states;
}

}  // namespace

std::string qemuCommand(const std::string& qemu, const std::string& elf, bool trace,
                        const std::string& log_path) {
  // timeout(1): a QEMU that never reaches the finisher is reported instead of waited on.
  std::string cmd = "timeout 600 '" + qemu + "' -machine virt -cpu " + kCpu +
                    " -m 128M -bios none -display none -monitor none -serial stdio -no-reboot"
                    " -kernel '" +
                    elf + "'";
  if (trace) cmd += " -singlestep -d cpu,nochain -D '" + log_path + "'";
  return cmd;
}

RunOutput runOnQemu(const std::string& qemu, const std::string& elf, const TraceRequest& trace,
                    const std::string& log_path) {
  RunOutput out;
  const bool tracing = trace.states != nullptr;
  const std::string cmd = qemuCommand(qemu, elf, tracing, log_path) + " </dev/null 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    out.error = "cannot start: " + cmd;
    return out;
  }
  std::string cur;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) {
    for (std::size_t i = 0; i < n; ++i) {
      if (buf[i] == '\n') {
        out.lines.push_back(cur);
        cur.clear();
      } else if (buf[i] != '\r') {
        cur.push_back(buf[i]);
      }
    }
  }
  if (!cur.empty()) out.lines.push_back(cur);
  const int status = pclose(pipe);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    out.error = "qemu exited with status " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + " (" + cmd + ")";
  }
  if (tracing) {
    std::ifstream probe(elf, std::ios::binary);
    char hdr[28] = {};
    probe.read(hdr, sizeof(hdr));
    std::uint32_t entry = 0;
    for (int k = 0; k < 4; ++k)
      entry |= static_cast<std::uint32_t>(static_cast<unsigned char>(hdr[24 + k])) << (8 * k);
    *trace.states = parseCpuLog(log_path, entry, trace.stop_pc);
  }
  return out;
}

}  // namespace gleanmer::cpu::differential
