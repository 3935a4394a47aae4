#include "gleanmer/bus/axi_router.h"

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace gleanmer::bus {

using sc_core::sc_time;
using sc_core::sc_time_stamp;

BusTopology parseBusTopology(const std::string& name) {
  if (name == "shared") return BusTopology::kShared;
  if (name == "crossbar") return BusTopology::kCrossbar;
  throw std::invalid_argument("unknown bus topology '" + name + "' (expected shared or crossbar)");
}

const char* busTopologyName(BusTopology topology) {
  return topology == BusTopology::kCrossbar ? "crossbar" : "shared";
}

AxiRouter::AxiRouter(sc_core::sc_module_name name, const Clock& clock, const RouterConfig& config)
    : sc_module(name),
      target_socket("target_socket"),
      initiator_socket("initiator_socket"),
      clock_(clock),
      config_(config),
      bursts_(config.width_bytes),
      dmi_ledger_([this](std::uint32_t master, std::uint64_t lo, std::uint64_t hi) {
        target_socket[static_cast<int>(master)]->invalidate_direct_mem_ptr(lo, hi);
      }) {
  target_socket.register_b_transport(this, &AxiRouter::b_transport);
  target_socket.register_transport_dbg(this, &AxiRouter::transport_dbg);
  target_socket.register_get_direct_mem_ptr(this, &AxiRouter::get_direct_mem_ptr);
  initiator_socket.register_invalidate_direct_mem_ptr(this, &AxiRouter::invalidate_direct_mem_ptr);
}

AxiRouter::~AxiRouter() = default;

std::uint32_t AxiRouter::addMaster(MasterConfig master) {
  Master m;
  m.window = OutstandingWindow(master.outstanding_limit);
  m.config = std::move(master);
  masters_.push_back(std::move(m));
  return static_cast<std::uint32_t>(masters_.size() - 1);
}

std::size_t AxiRouter::addTarget(const std::string& name, std::uint64_t base, std::uint64_t size) {
  Target t;
  t.name = name;
  targets_.push_back(std::move(t));
  const std::size_t index = targets_.size() - 1;
  map_.add(Region{name, base, size, index, 0});
  return index;
}

void AxiRouter::addRegion(const std::string& name, std::uint64_t base, std::uint64_t size,
                          std::size_t target, std::uint64_t offset) {
  if (target >= targets_.size()) {
    throw std::invalid_argument("address map: region '" + name + "' names an unknown target");
  }
  map_.add(Region{name, base, size, target, offset});
}

AxiRouter::ChannelState& AxiRouter::channelFor(bool write, std::size_t target) {
  auto& channels = write ? write_channels_ : read_channels_;
  const std::size_t index = channelIndex(target);
  if (channels.size() <= index) channels.resize(index + 1);
  if (!channels[index]) {
    channels[index] = std::make_unique<ChannelState>();
    channels[index]->arbiter = std::make_unique<Arbiter>(
        config_.arbitration, static_cast<std::uint32_t>(std::max<std::size_t>(masters_.size(), 1)));
  }
  return *channels[index];
}

bool AxiRouter::channelsFreeFor(std::uint32_t master, std::size_t target,
                                std::uint64_t cycle) const {
  const std::size_t index = channelIndex(target);
  for (const auto* channels : {&read_channels_, &write_channels_}) {
    if (index >= channels->size() || !(*channels)[index]) continue;  // never used: free
    const ChannelState& ch = *(*channels)[index];
    if (!ch.serve.empty() || !ch.gathering.empty()) return false;
    if (ch.channel.busyUntilFor(master) > cycle) return false;
  }
  return true;
}

std::uint64_t AxiRouter::readChannelBusyCycles(std::size_t target) const {
  const std::size_t i = config_.topology == BusTopology::kCrossbar ? target : 0;
  return i < read_channels_.size() && read_channels_[i] ? read_channels_[i]->channel.busyCycles()
                                                        : 0;
}

std::uint64_t AxiRouter::writeChannelBusyCycles(std::size_t target) const {
  const std::size_t i = config_.topology == BusTopology::kCrossbar ? target : 0;
  return i < write_channels_.size() && write_channels_[i] ? write_channels_[i]->channel.busyCycles()
                                                          : 0;
}

std::uint64_t AxiRouter::readyCycle(const sc_time& t) const {
  const std::uint64_t period = clock_.period().value();
  return (t.value() + period - 1) / period;  // first bus edge at or after t
}

void AxiRouter::waitForTurn(ChannelState& ch, Waiter& me, std::uint64_t ready) {
  // Sync to the ready time so that all contenders of this cycle meet, then gather one delta.
  const sc_time at = clock_.cycles(ready);
  if (at > sc_time_stamp()) wait(at - sc_time_stamp());
  ch.gathering.push_back(&me);
  wait(sc_core::SC_ZERO_TIME);
  if (!ch.gathering.empty()) {
    // First contender to resume closes the batch and arbitrates it.
    std::vector<ArbitrationRequest> requests;
    requests.reserve(ch.gathering.size());
    for (const Waiter* w : ch.gathering)
      requests.push_back({w->master, w->qos});
    for (std::size_t i : ch.arbiter->grantOrder(requests))
      ch.serve.push_back(ch.gathering[i]);
    ch.gathering.clear();
  }
  while (ch.serve.front() != &me)
    wait(ch.turn);
}

// b_transport in four steps: decode (region and AXI bursts), arbitrate (outstanding window,
// DMI revocation, channel grant), forward (to the target at its data phase) and book (channel
// occupancy, DMI hint, statistics).
void AxiRouter::b_transport(int port, tlm::tlm_generic_payload& gp, sc_time& delay) {
  Master& master = masters_.at(static_cast<std::size_t>(port));
  master.stats.transactions++;
  Transaction t;
  t.master_id = static_cast<std::uint32_t>(port);
  if (!decode(master, gp, delay, t)) return;
  arbitrate(master, gp, delay, t);
  forward(master, gp, t);
  book(master, gp, delay, t);
}

bool AxiRouter::decode(Master& master, tlm::tlm_generic_payload& gp, sc_time& delay,
                       Transaction& t) {
  t.address = gp.get_address();
  t.length = gp.get_data_length();
  t.ready0 = readyCycle(sc_time_stamp() + delay);
  t.region = map_.decode(t.address, t.length);
  if (t.region == nullptr) {
    // The interconnect's default slave answers DECERR.
    answerError(gp, delay, t, tlm::TLM_ADDRESS_ERROR_RESPONSE);
    master.stats.decode_errors++;
    return false;
  }
  gp.get_extension(t.ext);
  t.burst = burstOf(gp, t.ext);
  if (!bursts_.check(t.burst).empty()) {
    answerError(gp, delay, t, tlm::TLM_BURST_ERROR_RESPONSE);
    master.stats.burst_errors++;
    return false;
  }
  // Fast path: a transfer inside one 4 KB page and <= 256 beats is a single AXI burst.
  t.num_bursts = 1;
  t.beats = t.burst.beats;
  const bool single = t.burst.type != BurstType::kIncr ||
                      (t.burst.beats <= kAxiMaxBeats &&
                       t.address / kAxiPageBytes ==
                           (t.address + std::max<std::uint64_t>(t.length, 1) - 1) / kAxiPageBytes);
  if (!single) {
    const std::vector<Burst> parts = bursts_.split(t.burst);
    t.num_bursts = parts.size();
    t.beats = 0;
    for (const Burst& b : parts)
      t.beats += b.beats;
  }
  t.bus_cycles = config_.arbitration_cycles +
                 t.num_bursts * (config_.address_phase_cycles + config_.response_cycles) + t.beats;
  return true;
}

void AxiRouter::answerError(tlm::tlm_generic_payload& gp, sc_time& delay, const Transaction& t,
                            tlm::tlm_response_status status) {
  // Errors are answered after the address phase.
  const std::uint64_t done = t.ready0 + config_.address_phase_cycles;
  delay = clock_.cycles(done) - sc_time_stamp();
  gp.set_response_status(status);
  trace(t.master_id, gp, nullptr, t.address, 0, 0, t.ready0, t.ready0, done,
        config_.address_phase_cycles);
}

Burst AxiRouter::burstOf(const tlm::tlm_generic_payload& gp, const AxiExtension* ext) const {
  const std::uint64_t address = gp.get_address();
  const std::uint64_t length = gp.get_data_length();
  Burst burst;
  if (ext != nullptr && ext->burst != BurstType::kIncr) {
    burst.address = address;
    burst.beat_bytes = ext->size != 0 ? ext->size : config_.width_bytes;
    burst.beats =
        ext->length != 0 ? ext->length : static_cast<std::uint32_t>(length / burst.beat_bytes);
    burst.type = ext->burst;
    if (static_cast<std::uint64_t>(burst.beats) * burst.beat_bytes != length) burst.beats = 0;
    return burst;
  }
  const std::uint32_t size = ext != nullptr && ext->size != 0 ? ext->size : config_.width_bytes;
  if (ext == nullptr && gp.get_streaming_width() < length) {
    // TLM streaming (same address repeated) is an AXI FIXED burst of streaming-width beats.
    burst.address = address;
    burst.beat_bytes = gp.get_streaming_width();
    burst.beats = gp.get_streaming_width() == 0
                      ? 0
                      : static_cast<std::uint32_t>(length / gp.get_streaming_width());
    burst.type = BurstType::kFixed;
  } else if (ext == nullptr) {
    // A plain payload is one transfer of ceil(length / width) beats (decision 0033: the start
    // alignment is not charged, so any CPU access of <= width bytes is one beat).
    burst.address = address;
    burst.beat_bytes = size;
    burst.beats =
        static_cast<std::uint32_t>((std::max<std::uint64_t>(length, 1) + size - 1) / size);
    burst.transfer_bytes = length;
  } else {
    burst = bursts_.incrFor(address, length, size);
    if (ext->length != 0 && ext->length != burst.beats) {
      burst.beats = 0;  // inconsistent with the data length: rejected by check()
    }
  }
  return burst;
}

void AxiRouter::arbitrate(Master& master, tlm::tlm_generic_payload& gp, sc_time& delay,
                          Transaction& t) {
  // Outstanding window, then the channel.
  t.ready = master.window.admit(t.ready0);
  ChannelState& ch = channelFor(gp.is_write(), t.region->target);
  // Another master's DMI to targets behind this channel would bypass this transaction's
  // occupancy (and its own accesses would not delay this one): revoke it.
  dmi_ledger_.channelRequested(t.master_id, channelIndex(t.region->target));
  t.grant = t.ready;
  t.contended =
      ch.channel.contended(t.master_id, t.ready) || !ch.serve.empty() || !ch.gathering.empty();
  if (t.contended) {
    t.waiter = Waiter{t.master_id, t.ext != nullptr ? t.ext->qos : master.config.qos};
    waitForTurn(ch, t.waiter, t.ready);
    t.grant = ch.channel.earliestGrant(t.master_id, std::max(t.ready, readyCycle(sc_time_stamp())));
    delay = sc_core::SC_ZERO_TIME;
  } else {
    ch.arbiter->granted(t.master_id);
  }
}

void AxiRouter::forward(Master& master, tlm::tlm_generic_payload& gp, Transaction& t) {
  // The target sees the payload stamped with the master id, at the local address, at the time
  // its data phase starts.
  AxiExtension* stamped = t.ext;
  std::uint32_t saved_master = 0;
  if (stamped == nullptr) {
    stamped = &master.own_extension;
    *stamped = AxiExtension{};
    gp.set_extension(stamped);
  } else {
    saved_master = stamped->master_id;
  }
  stamped->master_id = t.master_id;
  const sc_time start_time = sc_time_stamp();
  const sc_time data_at =
      clock_.cycles(t.grant + config_.arbitration_cycles + config_.address_phase_cycles);
  sc_time target_delay = data_at - start_time;
  const sc_time target_delay_in = target_delay;
  // A WRAP burst's data is in beat order from its start address; targets see a linear access
  // of the wrap window, so rotate the data (and byte enables) around the call.
  const bool wrap = t.burst.type == BurstType::kWrap;
  const std::uint64_t wrap_shift = wrap ? t.address - bursts_.wrapBoundary(t.burst) : 0;
  const std::uint64_t target_address =
      (wrap ? bursts_.wrapBoundary(t.burst) : t.address) - t.region->base + t.region->offset;
  rotateWrapData(gp, t.length - wrap_shift);  // beat order -> linear
  gp.set_address(target_address);
  initiator_socket[static_cast<int>(t.region->target)]->b_transport(gp, target_delay);
  gp.set_address(t.address);
  rotateWrapData(gp, wrap_shift);  // linear -> beat order
  if (t.ext == nullptr) {
    gp.clear_extension(stamped);
  } else {
    stamped->master_id = saved_master;
  }
  const sc_time latency_time = (sc_time_stamp() + target_delay) - (start_time + target_delay_in);
  t.latency = (latency_time.value() + clock_.period().value() - 1) / clock_.period().value();
}

void AxiRouter::rotateWrapData(tlm::tlm_generic_payload& gp, std::uint64_t by) {
  const std::uint64_t length = gp.get_data_length();
  if (by == 0 || by == length) return;
  unsigned char* data = gp.get_data_ptr();
  std::rotate(data, data + by, data + length);
  unsigned char* be = gp.get_byte_enable_ptr();
  if (be != nullptr && gp.get_byte_enable_length() == length) std::rotate(be, be + by, be + length);
}

void AxiRouter::book(Master& master, tlm::tlm_generic_payload& gp, sc_time& delay,
                     const Transaction& t) {
  ChannelState& ch = channelFor(gp.is_write(), t.region->target);
  const std::uint64_t cost = t.bus_cycles + t.latency;
  const std::uint64_t completion = t.grant + cost;
  ch.channel.occupy(t.master_id, t.grant, cost);
  master.window.issue(completion);
  master.last_completion = completion;
  if (t.contended) {
    ch.serve.pop_front();
    ch.turn.notify(sc_core::SC_ZERO_TIME);
  }
  BusWaitExtension* waited = nullptr;
  gp.get_extension(waited);
  if (waited != nullptr) waited->wait = clock_.cycles(t.grant) - clock_.cycles(t.ready0);
  // The DMI hint only while DMI would be exact: nobody else on the target's channels from the
  // completion on (get_direct_mem_ptr checks the same).
  if (gp.is_dmi_allowed() && !channelsFreeFor(t.master_id, t.region->target, completion)) {
    gp.set_dmi_allowed(false);
  }
  delay = clock_.cycles(completion) - sc_time_stamp();

  Target& target = targets_[t.region->target];
  const bool ok = gp.get_response_status() == tlm::TLM_OK_RESPONSE;
  if (!ok) {
    master.stats.slave_errors++;
    target.stats.slave_errors++;
  }
  for (BusStats* s : {&master.stats, &target.stats}) {
    s->bursts += t.num_bursts;
    s->beats += t.beats;
    s->bytes += ok ? t.length : 0;
    s->busy_cycles += cost;
    s->wait_cycles += t.grant - t.ready0;
  }
  target.stats.transactions++;
  countPath(master, t.region->target, gp.is_write(), 1, t.beats);
  trace(t.master_id, gp, &target, t.address, t.num_bursts, t.beats, t.ready0, t.grant, completion,
        cost);
}

unsigned int AxiRouter::transport_dbg(int /*port*/, tlm::tlm_generic_payload& gp) {
  const std::uint64_t address = gp.get_address();
  const Region* region = map_.decode(address, gp.get_data_length());
  if (region == nullptr) {
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return 0;
  }
  gp.set_address(address - region->base + region->offset);
  const unsigned int n = initiator_socket[static_cast<int>(region->target)]->transport_dbg(gp);
  gp.set_address(address);
  return n;
}

bool AxiRouter::get_direct_mem_ptr(int port, tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi) {
  const std::uint64_t address = gp.get_address();
  const Region* region = map_.decode(address, 1);
  if (region == nullptr) {
    dmi.allow_none();
    return false;
  }
  const auto master_id = static_cast<std::uint32_t>(port);
  if (master_id < masters_.size() &&
      !channelsFreeFor(master_id, region->target, masters_[master_id].last_completion)) {
    // Another master occupies or waits for the channel: DMI would not be exact now. Refused for
    // this address only, so that the master may ask again later.
    dmi.set_start_address(address);
    dmi.set_end_address(address);
    dmi.allow_none();
    return false;
  }
  gp.set_address(address - region->base + region->offset);
  const bool granted =
      initiator_socket[static_cast<int>(region->target)]->get_direct_mem_ptr(gp, dmi);
  gp.set_address(address);
  // Back to global addresses, clipped to the region this master decoded.
  const std::uint64_t local_lo = region->offset;
  const std::uint64_t local_hi = local_lo + region->size - 1;
  std::uint64_t lo = std::max<std::uint64_t>(dmi.get_start_address(), local_lo);
  std::uint64_t hi = std::min<std::uint64_t>(dmi.get_end_address(), local_hi);
  if (granted && lo <= hi) {
    unsigned char* ptr = dmi.get_dmi_ptr() + (lo - dmi.get_start_address());
    dmi.set_dmi_ptr(ptr);
    dmi.set_start_address(lo - local_lo + region->base);
    dmi.set_end_address(hi - local_lo + region->base);
    const std::uint64_t period = clock_.period().value();
    Target& target = targets_[region->target];
    target.dmi_read_cycles = (dmi.get_read_latency().value() + period - 1) / period;
    target.dmi_write_cycles = (dmi.get_write_latency().value() + period - 1) / period;
    const sc_time bus = clock_.cycles(singleBeatCycles());
    dmi.set_read_latency(dmi.get_read_latency() + bus);
    dmi.set_write_latency(dmi.get_write_latency() + bus);
    if (master_id < masters_.size()) {
      dmi_ledger_.recordGrant(DmiGrant{master_id, region->target, channelIndex(region->target),
                                       dmi.get_start_address(), dmi.get_end_address(),
                                       (dmi.get_read_latency().value() + period - 1) / period,
                                       (dmi.get_write_latency().value() + period - 1) / period});
      DmiBookingExtension* booking = nullptr;
      gp.get_extension(booking);
      if (booking != nullptr) {
        booking->booking = this;
        booking->master = master_id;
      }
    }
    return true;
  }
  dmi.set_start_address(region->base);
  dmi.set_end_address(region->end() - 1);
  dmi.allow_none();
  return false;
}

void AxiRouter::bookDmiAccess(std::uint32_t master, bool write, std::uint64_t address,
                              const sc_time& issue) {
  const Region* region = map_.decode(address, 1);
  if (region == nullptr) return;
  ChannelState& ch = channelFor(write, region->target);
  dmi_ledger_.book(ch.channel, *ch.arbiter, master, write, region->target, address,
                   readyCycle(issue));
}

void AxiRouter::countDmiAccesses(std::uint32_t master, bool write, std::uint64_t address,
                                 std::uint64_t length, std::uint64_t count) {
  const Region* region = map_.decode(address, std::max<std::uint64_t>(length, 1));
  if (region == nullptr || count == 0 || master >= masters_.size()) return;
  Target& target = targets_[region->target];
  // As a plain payload through b_transport: one transfer of ceil(length / width) beats (decode).
  const std::uint64_t beats =
      (std::max<std::uint64_t>(length, 1) + config_.width_bytes - 1) / config_.width_bytes;
  const std::uint64_t cost = std::uint64_t{config_.arbitration_cycles} +
                             config_.address_phase_cycles + beats + config_.response_cycles +
                             (write ? target.dmi_write_cycles : target.dmi_read_cycles);
  for (BusStats* s : {&masters_[master].stats, &target.stats}) {
    s->transactions += count;
    s->bursts += count;
    s->beats += count * beats;
    s->bytes += count * length;
    s->busy_cycles += count * cost;
  }
  channelFor(write, region->target).channel.countBusyCycles(count * cost);
  countPath(masters_[master], region->target, write, count, count * beats);
}

void AxiRouter::countPath(Master& master, std::size_t target, bool write, std::uint64_t count,
                          std::uint64_t beats) {
  if (master.paths.size() <= target) master.paths.resize(targets_.size());
  PathStats& p = master.paths[target];
  (write ? p.writes : p.reads) += count;
  (write ? p.write_beats : p.read_beats) += beats;
}

PathStats AxiRouter::pathStats(std::size_t m, std::size_t t) const {
  const Master& master = masters_.at(m);
  return t < master.paths.size() ? master.paths[t] : PathStats{};
}

void AxiRouter::invalidate_direct_mem_ptr(int port, sc_dt::uint64 start, sc_dt::uint64 end) {
  const auto target = static_cast<std::size_t>(port);
  for (const Region& r : map_.regions()) {
    if (r.target != target) continue;
    const std::uint64_t local_lo = r.offset;
    const std::uint64_t local_hi = local_lo + r.size - 1;
    if (end < local_lo || start > local_hi) continue;
    const std::uint64_t lo = std::max<std::uint64_t>(start, local_lo) - local_lo + r.base;
    const std::uint64_t hi = std::min<std::uint64_t>(end, local_hi) - local_lo + r.base;
    dmi_ledger_.targetInvalidated(target, lo, hi);
    for (unsigned int m = 0; m < target_socket.size(); ++m) {
      target_socket[static_cast<int>(m)]->invalidate_direct_mem_ptr(lo, hi);
    }
  }
}

const char* axiResponseName(tlm::tlm_response_status status) {
  switch (status) {
    case tlm::TLM_OK_RESPONSE:
      return "OKAY";
    case tlm::TLM_ADDRESS_ERROR_RESPONSE:
      return "DECERR";  // no target at the address: the interconnect's default slave
    case tlm::TLM_INCOMPLETE_RESPONSE:
      return "INCOMPLETE";  // the target never answered (a model bug, never on a bus)
    default:
      return "SLVERR";  // the target (or the router, for a malformed burst) refused the access
  }
}

void AxiRouter::writeTraceHeader(std::ostream& os) const {
  os << "# Gleanmer VP bus trace: one line per transaction through the router (the CPU's DMI "
        "accesses are not listed)\n"
     << "# times in cycles of the bus clock '" << clock_.name() << "' ("
     << clock_.frequencyHz() / 1e6 << " MHz); wait = grant - issue, busy = cycles on the channel\n"
     << "# issue grant done master target cmd address bytes bursts beats wait busy response\n";
}

void AxiRouter::trace(std::uint32_t master, const tlm::tlm_generic_payload& gp,
                      const Target* target, std::uint64_t address, std::size_t bursts,
                      std::uint64_t beats, std::uint64_t issue, std::uint64_t grant,
                      std::uint64_t done, std::uint64_t busy) const {
  if (trace_ == nullptr) return;
  std::ostream& os = *trace_;
  os << issue << ' ' << grant << ' ' << done << ' ' << masters_[master].config.name << ' '
     << (target != nullptr ? target->name : std::string("-")) << ' '
     << (gp.is_write() ? 'W' : 'R') << " 0x" << std::hex << std::setw(8) << std::setfill('0')
     << address << std::dec << std::setfill(' ') << ' ' << gp.get_data_length() << ' ' << bursts
     << ' ' << beats << ' ' << grant - issue << ' ' << busy << ' '
     << axiResponseName(gp.get_response_status()) << '\n';
}

void AxiRouter::printStats(std::ostream& os) const {
  auto row = [&os](const std::string& kind, const std::string& name, const BusStats& s) {
    os << "  " << std::left << std::setw(7) << kind << std::setw(14) << name << std::right
       << std::setw(12) << s.transactions << std::setw(12) << s.beats << std::setw(14) << s.bytes
       << std::setw(14) << s.busy_cycles << std::setw(12) << s.wait_cycles << std::setw(8)
       << (s.decode_errors + s.slave_errors + s.burst_errors) << '\n';
  };
  os << "  " << std::left << std::setw(21) << "bus" << std::right << std::setw(12) << "transactions"
     << std::setw(12) << "beats" << std::setw(14) << "bytes" << std::setw(14) << "busy_cycles"
     << std::setw(12) << "wait_cycles" << std::setw(8) << "errors" << '\n';
  for (const Master& m : masters_)
    row("master", m.config.name, m.stats);
  for (const Target& t : targets_)
    row("target", t.name, t.stats);
}

const config::Fields<RouterConfig>& RouterConfig::fields() {
  using R = RouterConfig;
  static const config::Fields<R> f = {
      config::number<R>("width_bytes", &R::width_bytes, "bytes", 1, 64,
                        "data bus width (power of two)")
          .pow2()
          .plausible(4, 16,
                     "AXI-4 data buses of small SoCs are 32 to 128 bits; the CPU is 32-bit "
                     "and the records are 64-bit aligned"),
      config::number<R>("address_phase_cycles", &R::address_phase_cycles, "cycles", 0, 64,
                        "AR/AW address handshake per AXI burst")
          .plausible(1, 2,
                     "one AxVALID/AxREADY handshake; a second cycle with a register slice "
                     "on the address channel"),
      config::number<R>("response_cycles", &R::response_cycles, "cycles", 0, 64,
                        "R-last / B response handshake back to the master, per AXI burst")
          .plausible(0, 2,
                     "0 when the master takes RLAST with the last beat unregistered; 1-2 "
                     "through the interconnect's response register slice"),
      config::number<R>("arbitration_cycles", &R::arbitration_cycles, "cycles", 0, 64,
                        "arbitration per transaction granted (before its address phase)")
          .plausible(0, 2,
                     "a combinational arbiter grants in the address cycle (0); a registered "
                     "grant takes 1, a two-level crossbar 2"),
      config::choice<R>(
          "arbitration", &R::arbitration,
          {{"round_robin", ArbitrationPolicy::kRoundRobin}, {"qos", ArbitrationPolicy::kQos}},
          "arbitration policy"),
      config::choice<R>("topology", &R::topology,
                        {{"shared", BusTopology::kShared}, {"crossbar", BusTopology::kCrossbar}},
                        "one shared read+write channel pair, or one pair per target"),
  };
  return f;
}

}  // namespace gleanmer::bus
