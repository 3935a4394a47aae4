#include "gleanmer/accel/register_block.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "gleanmer/accel_regs.h"

namespace gleanmer::accel {

void AccelRegisterBlock::addPageRegister(unsigned page, std::uint32_t offset, Register reg) {
  if (page >= GLEANMER_ACCEL_NUM_PAGES || offset >= GLEANMER_ACCEL_PAGE_SIZE) {
    throw std::invalid_argument(std::string(name()) + ": register '" + reg.name + "' at page " +
                                std::to_string(page) + " offset " + std::to_string(offset) +
                                " is outside the accelerator window");
  }
  addRegister(page * GLEANMER_ACCEL_PAGE_SIZE + offset, std::move(reg));
}

void AccelRegisterBlock::addReadOnly(unsigned page, std::uint32_t offset, const char* name,
                                     std::function<std::uint32_t()> read) {
  addPageRegister(page, offset, readOnly(name, std::move(read)));
}

void AccelRegisterBlock::addCounter(unsigned page, std::uint32_t offset, const char* name,
                                    std::function<std::uint64_t()> read) {
  addReadOnly(page, offset, name,
              [count = std::move(read)] { return static_cast<std::uint32_t>(count()); });
}

}  // namespace gleanmer::accel
