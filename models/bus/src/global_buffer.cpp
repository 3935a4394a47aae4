#include "gleanmer/bus/global_buffer.h"

#include "gleanmer/bus/axi_extension.h"

namespace gleanmer::bus {

GlobalBuffer::GlobalBuffer(sc_core::sc_module_name name, const Clock& clock,
                           const GlobalBufferConfig& config)
    : Sram(name, clock,
           SramConfig{config.size_bytes, config.read_latency_cycles, config.write_latency_cycles,
                      /*dmi=*/false, config.word_bytes, config.bus_width_bytes}) {}

RequesterCounters GlobalBuffer::total() const {
  RequesterCounters t;
  for (const auto& [id, c] : counters_) {
    t.reads += c.reads;
    t.writes += c.writes;
    t.read_bytes += c.read_bytes;
    t.write_bytes += c.write_bytes;
    t.errors += c.errors;
  }
  return t;
}

void GlobalBuffer::onTransport(const tlm::tlm_generic_payload& gp, bool ok) {
  if (gp.get_command() == tlm::TLM_IGNORE_COMMAND) return;
  RequesterCounters& c = counters_[masterIdOf(gp)];
  if (!ok) {
    c.errors++;
    return;
  }
  std::uint64_t bytes = gp.get_data_length();
  if (const unsigned char* be = gp.get_byte_enable_ptr(); be != nullptr) {
    bytes = 0;
    for (unsigned int i = 0; i < gp.get_data_length(); ++i) {
      bytes += be[i % gp.get_byte_enable_length()] != 0 ? 1 : 0;
    }
  }
  if (gp.is_write()) {
    c.writes++;
    c.write_bytes += bytes;
    const std::uint64_t width =
        gp.get_streaming_width() != 0 && gp.get_streaming_width() < gp.get_data_length()
            ? gp.get_streaming_width()
            : gp.get_data_length();
    const std::uint64_t end = gp.get_address() + width;
    if (end > high_water_) high_water_ = end;
  } else {
    c.reads++;
    c.read_bytes += bytes;
  }
}

}  // namespace gleanmer::bus
