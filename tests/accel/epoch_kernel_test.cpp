// EpochKernel: the kernel and its slab table are built on the first frame, kept (with the
// kernel's state) while the setup's kernel_epoch stays the same, and rebuilt from the new setup
// when it changes.
#include "gleanmer/accel/epoch_kernel.h"

#include <gtest/gtest.h>

#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/scanline_segmenter.h"

using namespace gleanmer;

namespace {

// A stand-in kernel that remembers what it was built from and carries state between rows.
struct ProbeKernel {
  ProbeKernel(const gmmap::CameraIntrinsics& k, const gmmap::GmmapParams& p,
              const gmmap::SlabTable& s)
      : width(k.width), max_depth(p.max_depth), slabs(&s) {}
  int width;
  float max_depth;
  const gmmap::SlabTable* slabs;
  int rows = 0;  // state the engine's rows accumulate
};

accel::FrameSetup setup(std::uint64_t epoch, float max_depth) {
  accel::FrameSetup s;
  s.params = gmmap::presetTumRoom();
  s.params.max_depth = max_depth;
  s.kernel_epoch = epoch;
  return s;
}

}  // namespace

TEST(EpochKernel, BuildsOnceAndKeepsTheKernelWhileTheEpochIsTheSame) {
  accel::EpochKernel<ProbeKernel> ek;
  EXPECT_FALSE(ek.ready());
  const accel::FrameSetup a = setup(0, 6.0f);
  ProbeKernel& k = ek.prepare(a);
  EXPECT_TRUE(ek.ready());
  EXPECT_EQ(ek.builds(), 1u);
  EXPECT_EQ(ek.epoch(), 0u);
  EXPECT_EQ(k.width, a.config.intrinsics.width);
  EXPECT_EQ(k.max_depth, 6.0f);
  // The kernel's slab table is the one of the setup's camera and parameters.
  const gmmap::SlabTable expect(a.config.intrinsics, a.params);
  EXPECT_EQ(k.slabs->upperBounds(), expect.upperBounds());
  k.rows = 5;
  // Same epoch (even with other values in the setup: the epoch is what says "rebuild"): the
  // same kernel, its state kept.
  const accel::FrameSetup same = setup(0, 12.0f);
  ProbeKernel& again = ek.prepare(same);
  EXPECT_EQ(&again, &k);
  EXPECT_EQ(again.rows, 5);
  EXPECT_EQ(again.max_depth, 6.0f);
  EXPECT_EQ(ek.builds(), 1u);
}

TEST(EpochKernel, RebuildsKernelAndSlabTableOnANewEpoch) {
  accel::EpochKernel<ProbeKernel> ek;
  ek.prepare(setup(3, 6.0f)).rows = 7;
  const std::size_t slabs6 = ek.prepare(setup(3, 6.0f)).slabs->upperBounds().size();
  const accel::FrameSetup b = setup(4, 12.0f);
  ProbeKernel& k = ek.prepare(b);
  EXPECT_EQ(ek.builds(), 2u);
  EXPECT_EQ(ek.epoch(), 4u);
  EXPECT_EQ(k.rows, 0);  // a fresh kernel
  EXPECT_EQ(k.max_depth, 12.0f);
  const gmmap::SlabTable expect(b.config.intrinsics, b.params);
  EXPECT_EQ(k.slabs->upperBounds(), expect.upperBounds());
  EXPECT_GT(k.slabs->upperBounds().size(), slabs6);  // a deeper range needs more slabs
  // Back to an earlier epoch number is a change too.
  ek.prepare(setup(3, 6.0f));
  EXPECT_EQ(ek.builds(), 3u);
  EXPECT_EQ(ek.epoch(), 3u);
}

TEST(EpochKernel, HoldsTheGoldenSegmenter) {
  // The engine's real kernel type: built once per epoch over the held slab table.
  accel::EpochKernel<gmmap::ScanlineSegmenter> ek;
  const accel::FrameSetup s = setup(1, 6.0f);
  gmmap::ScanlineSegmenter& k = ek.prepare(s);
  EXPECT_EQ(&ek.prepare(s), &k);
  EXPECT_EQ(ek.builds(), 1u);
}
