#include "gleanmer/platform/interrupt_controller.h"

#include <stdexcept>
#include <string>

namespace gleanmer::platform {

using bus::RegisterAccess;

namespace {
constexpr std::uint32_t kSourceMask = ~std::uint32_t{1};  // source 0 does not exist
}

InterruptController::InterruptController(sc_core::sc_module_name name, const bus::Clock& clock,
                                         std::uint32_t latency_cycles)
    : RegisterDevice(name, clock, latency_cycles), irq("irq") {
  addRegister(kIntcPending, readOnly("PENDING", [this] { return pending_; }));
  addRegister(kIntcEnable,
              Register{"ENABLE", RegisterAccess::kReadWrite, [this] { return enable_; },
                       [this](std::uint32_t v) {
                         enable_ = v & kSourceMask;
                         update();
                         return true;
                       },
                       nullptr, bus::kWidth4});
  addRegister(kIntcClaim, Register{"CLAIM", RegisterAccess::kReadWrite, [this] { return claim(); },
                                   [this](std::uint32_t v) { return complete(v); },
                                   /*peek=*/[] { return std::uint32_t{0}; }, bus::kWidth4});
  addRegister(kIntcLevel, readOnly("LEVEL", [this] { return level_; }));
  addRegister(kIntcTrigger, Register{"TRIGGER", RegisterAccess::kWriteOnly, nullptr,
                                     [this](std::uint32_t v) {
                                       if (v == 0 || v >= kIntcMaxSources) return false;
                                       raise(v);
                                       return true;
                                     },
                                     nullptr, bus::kWidth4});
  SC_METHOD(drive);
  sensitive << changed_;
}

void InterruptController::connectSource(unsigned source,
                                        const sc_core::sc_signal_in_if<bool>& line) {
  if (source == 0 || source >= kIntcMaxSources) {
    throw std::invalid_argument(std::string(name()) + ": no interrupt source " +
                                std::to_string(source));
  }
  sc_core::sc_spawn_options opts;
  opts.spawn_method();
  opts.set_sensitivity(&line.value_changed_event());
  opts.dont_initialize();
  sc_core::sc_spawn([this, source, &line] { setLevel(source, line.read()); },
                    (std::string("source") + std::to_string(source)).c_str(), &opts);
}

void InterruptController::raise(unsigned source) {
  if (source == 0 || source >= kIntcMaxSources) return;
  pending_ |= 1u << source;
  update();
}

void InterruptController::setLevel(unsigned source, bool level) {
  if (source == 0 || source >= kIntcMaxSources) return;
  const std::uint32_t bit = 1u << source;
  const bool was = (level_ & bit) != 0;
  level_ = level ? (level_ | bit) : (level_ & ~bit);
  if (level && !was) raise(source);
}

std::uint32_t InterruptController::claim() {
  const std::uint32_t ready = pending_ & enable_ & ~in_service_;
  if (ready == 0) return 0;
  const auto id = static_cast<std::uint32_t>(__builtin_ctz(ready));
  pending_ &= ~(1u << id);
  in_service_ |= 1u << id;
  claims_++;
  update();
  return id;
}

bool InterruptController::complete(std::uint32_t id) {
  if (id == 0 || id >= kIntcMaxSources || (in_service_ & (1u << id)) == 0) return false;
  in_service_ &= ~(1u << id);
  update();
  return true;
}

void InterruptController::update() {
  changed_.notify(sc_core::SC_ZERO_TIME);
}

void InterruptController::drive() {
  irq.write((pending_ & enable_ & ~in_service_) != 0);
}

}  // namespace gleanmer::platform
