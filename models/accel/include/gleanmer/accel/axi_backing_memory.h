#pragma once
// AxiBackingMemory: the Gaussian cache's backing memory in the VP (docs/cache.md, "How the
// SystemC adaptor should use it"): every line fill, write-back, write-through or uncached access
// is one tlm_generic_payload from the Gaussian management engine's initiator socket (a bus master
// "gm") to GLEANMER_GLB_BASE + offset, with the AXI attribute extension (INCR, beats of the bus
// width). b_transport's delay becomes cycles of the engine's clock:
//
//   issue time   = base + info.issue * period   (the engine's local time of the access)
//   delay        = max(0, issue time - sc_time_stamp())
//   latency      = ceil((completion - issue time) / period),  completion = sc_time_stamp() + delay
//
// so contention with the CPU and the other masters (the router may wait()) is in the latency the
// cache returns. `base` is set by the engine (setBase) when it starts a unit of work at a clock
// edge; the engine's local time is the cycle accumulator the cache adds to.
// peek/poke are transport_dbg (untimed). A response error throws AxiBusError (the cache stays
// consistent, the engine reports a BUS_ERROR status).
#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <stdexcept>
#include <systemc>
#include <tlm>

#include "gleanmer/bus/axi_extension.h"
#include "gleanmer/cache/backing_memory.h"
#include "gleanmer/core/clock.h"

namespace gleanmer::accel {

class AxiBusError : public std::runtime_error {
 public:
  AxiBusError(const std::string& what, std::uint32_t offset)
      : std::runtime_error(what), offset_(offset) {}
  std::uint32_t offset() const { return offset_; }

 private:
  std::uint32_t offset_;
};

struct AxiBackingStats {
  std::uint64_t read_bursts = 0;
  std::uint64_t write_bursts = 0;
  std::uint64_t read_bytes = 0;
  std::uint64_t write_bytes = 0;
  std::uint64_t cycles = 0;  // latency returned to the cache (engine cycles)
};

class AxiBackingMemory : public sc_core::sc_module, public cache::BackingMemory {
 public:
  tlm_utils::simple_initiator_socket<AxiBackingMemory> socket;

  // `clock`: the engine's clock (its period converts the delays); `base_address`: the global
  // buffer's bus address; `capacity`: its size in bytes; `bus_width_bytes`: the bus beat (the
  // cache's single-beat uncached accesses are this wide).
  AxiBackingMemory(sc_core::sc_module_name name, const bus::Clock& clock,
                   std::uint64_t base_address, std::uint32_t capacity,
                   std::uint32_t bus_width_bytes = 8);
  ~AxiBackingMemory() override { gp_.clear_extension(&ext_); }

  // The time local cycle 0 of the current unit of work refers to (an edge of the engine clock).
  void setBase(const sc_core::sc_time& base) { base_ = base; }
  const sc_core::sc_time& base() const { return base_; }

  std::uint32_t capacity() const override { return capacity_; }
  std::uint32_t busWidthBytes() const override { return bus_width_bytes_; }
  cache::Cycles readBurst(std::uint32_t off, void* dst, std::uint32_t n,
                          const cache::BurstInfo& info) override;
  cache::Cycles writeBurst(std::uint32_t off, const void* src, std::uint32_t n,
                           const cache::BurstInfo& info) override;
  void peek(std::uint32_t off, void* dst, std::uint32_t n) const override;
  void poke(std::uint32_t off, const void* src, std::uint32_t n) override;

  const AxiBackingStats& stats() const { return stats_; }

 private:
  cache::Cycles transfer(tlm::tlm_command cmd, std::uint32_t off, std::uint8_t* data,
                         std::uint32_t n, const cache::BurstInfo& info);
  void debug(tlm::tlm_command cmd, std::uint32_t off, std::uint8_t* data, std::uint32_t n) const;

  const bus::Clock& clock_;
  std::uint64_t base_address_;
  std::uint32_t capacity_;
  std::uint32_t bus_width_bytes_;
  sc_core::sc_time base_ = sc_core::SC_ZERO_TIME;
  AxiBackingStats stats_;
  tlm::tlm_generic_payload gp_;
  bus::AxiExtension ext_;
};

}  // namespace gleanmer::accel
