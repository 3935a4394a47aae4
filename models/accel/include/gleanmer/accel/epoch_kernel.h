#pragma once
// EpochKernel<Kernel>: a golden row kernel of an engine (gmmap::ScanlineSegmenter for SS,
// gmmap::SegmentFusion for SF) together with the slab table it refers to, both built from a
// frame's FrameSetup and rebuilt only when the setup's kernel_epoch changes (new intrinsics or
// parameters; frame_config.h). Frames of the same epoch keep the kernel and whatever state it
// carries between rows. `Kernel` is constructed as Kernel(intrinsics, params, slabs) and keeps a
// reference to the slab table, so an EpochKernel is neither copied nor moved.
#include <cstdint>
#include <optional>

#include "gleanmer/accel/frame_config.h"
#include "gleanmer/gmmap/slab_table.h"

namespace gleanmer::accel {

template <typename Kernel>
class EpochKernel {
 public:
  EpochKernel() = default;
  EpochKernel(const EpochKernel&) = delete;
  EpochKernel& operator=(const EpochKernel&) = delete;

  // The kernel for `setup`: the one built before when the epoch is the same, else a new one
  // (the slab table first, then the kernel over it).
  Kernel& prepare(const FrameSetup& setup) {
    if (kernel_ && setup.kernel_epoch == epoch_) return *kernel_;
    kernel_.reset();  // it refers to the slab table about to be replaced
    slabs_.emplace(setup.config.intrinsics, setup.params);
    kernel_.emplace(setup.config.intrinsics, setup.params, *slabs_);
    epoch_ = setup.kernel_epoch;
    builds_++;
    return *kernel_;
  }

  // Whether prepare() has built a kernel, and the epoch it was built for.
  bool ready() const { return kernel_.has_value(); }
  std::uint64_t epoch() const { return epoch_; }
  // How many times prepare() built the kernel (tests: once per epoch).
  std::uint64_t builds() const { return builds_; }

 private:
  std::uint64_t epoch_ = ~0ull;
  std::optional<gmmap::SlabTable> slabs_;
  std::optional<Kernel> kernel_;
  std::uint64_t builds_ = 0;
};

}  // namespace gleanmer::accel
