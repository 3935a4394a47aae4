// DmiBookingLedger (kernel-free): each rule of the DMI booking protocol (docs/dmi-booking.md)
// on its own: revocation of other masters' grants behind a requested channel, booking of DMI
// accesses until ready + the granted latency, nothing booked through a revoked grant.
#include "gleanmer/bus/dmi_booking_ledger.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <tuple>
#include <vector>

using namespace gleanmer::bus;

namespace {

constexpr std::uint32_t kCpu = 0;
constexpr std::uint32_t kEngine = 1;

using Revocation = std::tuple<std::uint32_t, std::uint64_t, std::uint64_t>;  // master, lo, hi

struct Fixture {
  std::vector<Revocation> revoked;
  DmiBookingLedger ledger{[this](std::uint32_t m, std::uint64_t lo, std::uint64_t hi) {
    revoked.emplace_back(m, lo, hi);
  }};
  Channel channel;
  Arbiter arbiter{ArbitrationPolicy::kRoundRobin, 2};
};

// The CPU's grant of the SRAM [0x1000, 0x1FFF] (target 0, channel 0): reads cost 4 cycles,
// writes 3.
DmiGrant sramGrant(std::uint32_t master = kCpu, std::size_t target = 0, std::size_t channel = 0) {
  return DmiGrant{master, target, channel, 0x1000, 0x1FFF, 4, 3};
}

}  // namespace

TEST(DmiBookingLedger, AnotherMastersRequestRevokesTheGrantBehindTheChannel) {
  Fixture f;
  f.ledger.recordGrant(sramGrant());
  f.ledger.channelRequested(kEngine, 0);
  EXPECT_EQ(f.revoked, (std::vector<Revocation>{{kCpu, 0x1000, 0x1FFF}}));
  EXPECT_TRUE(f.ledger.grants().empty());
  // Revoked once: a second request finds nothing left to revoke.
  f.ledger.channelRequested(kEngine, 0);
  EXPECT_EQ(f.revoked.size(), 1u);
}

TEST(DmiBookingLedger, AMastersOwnRequestRevokesNothing) {
  Fixture f;
  f.ledger.recordGrant(sramGrant());
  f.ledger.channelRequested(kCpu, 0);
  EXPECT_TRUE(f.revoked.empty());
  EXPECT_EQ(f.ledger.grants().size(), 1u);
}

TEST(DmiBookingLedger, ARequestRevokesOnlyGrantsBehindThatChannel) {
  // Crossbar: the SRAM (target 0) and the global buffer (target 1) have their own channels.
  Fixture f;
  f.ledger.recordGrant(sramGrant(kCpu, 0, 0));
  f.ledger.recordGrant(DmiGrant{kCpu, 1, 1, 0x8000, 0x8FFF, 4, 3});
  f.ledger.channelRequested(kEngine, 1);
  EXPECT_EQ(f.revoked, (std::vector<Revocation>{{kCpu, 0x8000, 0x8FFF}}));
  ASSERT_EQ(f.ledger.grants().size(), 1u);
  EXPECT_EQ(f.ledger.grants()[0].target, 0u);
}

TEST(DmiBookingLedger, GrantingTheSameRangeAgainReplacesTheGrant) {
  Fixture f;
  f.ledger.recordGrant(sramGrant());
  DmiGrant slower = sramGrant();
  slower.read_cycles = 9;
  f.ledger.recordGrant(slower);
  ASSERT_EQ(f.ledger.grants().size(), 1u);
  EXPECT_EQ(f.ledger.grants()[0].read_cycles, 9u);
  f.ledger.channelRequested(kEngine, 0);
  EXPECT_EQ(f.revoked.size(), 1u);  // one invalidation, not one per grant handed out
}

TEST(DmiBookingLedger, ABookedAccessOccupiesTheChannelUntilReadyPlusTheGrantedLatency) {
  Fixture f;
  f.ledger.recordGrant(sramGrant());
  f.arbiter.granted(kEngine);
  EXPECT_TRUE(f.ledger.book(f.channel, f.arbiter, kCpu, false, 0, 0x1004, 10));
  // Other masters wait for the read (ready 10 + 4 cycles); the CPU never waits for itself.
  EXPECT_EQ(f.channel.busyUntilFor(kEngine), 14u);
  EXPECT_EQ(f.channel.busyUntilFor(kCpu), 0u);
  EXPECT_EQ(f.arbiter.lastGranted(), kCpu);
  // A write books the write latency.
  EXPECT_TRUE(f.ledger.book(f.channel, f.arbiter, kCpu, true, 0, 0x1008, 20));
  EXPECT_EQ(f.channel.busyUntilFor(kEngine), 23u);
  // Booked occupancy is not bus traffic: the channel's busy cycles do not count it.
  EXPECT_EQ(f.channel.busyCycles(), 0u);
}

TEST(DmiBookingLedger, NothingIsBookedThroughARevokedGrant) {
  Fixture f;
  f.ledger.recordGrant(sramGrant());
  f.ledger.channelRequested(kEngine, 0);
  f.arbiter.granted(kEngine);
  EXPECT_FALSE(f.ledger.book(f.channel, f.arbiter, kCpu, false, 0, 0x1004, 10));
  EXPECT_EQ(f.channel.busyUntilFor(kEngine), 0u);
  EXPECT_EQ(f.arbiter.lastGranted(), kEngine);
}

TEST(DmiBookingLedger, NothingIsBookedOutsideTheMastersGrant) {
  Fixture f;
  f.ledger.recordGrant(sramGrant());
  EXPECT_FALSE(f.ledger.book(f.channel, f.arbiter, kCpu, false, 0, 0x2000, 10));     // past hi
  EXPECT_FALSE(f.ledger.book(f.channel, f.arbiter, kCpu, false, 1, 0x1004, 10));     // other target
  EXPECT_FALSE(f.ledger.book(f.channel, f.arbiter, kEngine, false, 0, 0x1004, 10));  // not its
  EXPECT_EQ(f.channel.busyUntil(), 0u);
}

TEST(DmiBookingLedger, ATargetsInvalidationDropsTheOverlappingGrants) {
  Fixture f;
  f.ledger.recordGrant(sramGrant());
  f.ledger.recordGrant(DmiGrant{kCpu, 0, 0, 0x4000, 0x4FFF, 4, 3});
  f.ledger.targetInvalidated(0, 0x1800, 0x1803);
  // The target's invalidation reaches the masters through the router: no revoke callback.
  EXPECT_TRUE(f.revoked.empty());
  ASSERT_EQ(f.ledger.grants().size(), 1u);
  EXPECT_EQ(f.ledger.grants()[0].lo, 0x4000u);
  EXPECT_FALSE(f.ledger.book(f.channel, f.arbiter, kCpu, false, 0, 0x1004, 10));
}
