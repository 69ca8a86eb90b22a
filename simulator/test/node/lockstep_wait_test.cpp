// The simulator's waits on a fake clock: the pump advances time and delivers messages at
// the times the test says, so every timeout is exact and no test sleeps.

#include "lockstep_wait.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>

namespace navbench::simnode {
namespace {

using std::chrono::milliseconds;

// Fake time; `at(ms, f)` makes the pump run f once the clock has reached ms.
struct FakeBus {
  WaitClock::TimePoint start{};
  milliseconds elapsed{0};
  std::multimap<long long, std::function<void()>> deliveries;
  int pumps = 0;
  int announces = 0;
  bool stop = false;

  void at(long long ms, std::function<void()> f) { deliveries.emplace(ms, std::move(f)); }

  WaitClock clock() {
    return {[this] { return start + elapsed; },
            [this](int timeout_ms) {
              ++pumps;
              EXPECT_GE(timeout_ms, 0);
              elapsed += milliseconds(timeout_ms);
              while (!deliveries.empty() && deliveries.begin()->first <= elapsed.count()) {
                auto f = deliveries.begin()->second;
                deliveries.erase(deliveries.begin());
                f();
              }
            },
            [this] { return stop; }};
  }
};

TEST(WaitForReadyTest, ReturnsOnceAllAreReadyAndAnnouncesMeanwhile) {
  LockstepBarrier barrier({"a", "b"});
  FakeBus bus;
  bus.at(100, [&] { barrier.onReady("a"); });
  bus.at(1000, [&] { barrier.onReady("b"); });
  const auto failure =
      waitForReady(barrier, bus.clock(), milliseconds(5000), [&] { ++bus.announces; });
  EXPECT_FALSE(failure.has_value()) << *failure;
  EXPECT_EQ(bus.elapsed.count(), 1000);
  // at once, then every 200 ms (strictly more than 200 ms apart: 220, 440, ... 880)
  EXPECT_EQ(bus.announces, 5);
}

TEST(WaitForReadyTest, TimeoutNamesWhoIsMissing) {
  LockstepBarrier barrier({"a", "ghost", "b"});
  FakeBus bus;
  bus.at(0, [&] {
    barrier.onReady("a");
    barrier.onReady("b");
  });
  const auto failure = waitForReady(barrier, bus.clock(), milliseconds(1000), [] {});
  ASSERT_TRUE(failure.has_value());
  EXPECT_EQ(*failure, "participants not ready after 1000 ms: ghost");
  EXPECT_GT(bus.elapsed.count(), 1000);
  EXPECT_LE(bus.elapsed.count(), 1020);
}

TEST(WaitForReadyTest, AStopEndsTheWait) {
  LockstepBarrier barrier({"a"});
  FakeBus bus;
  bus.at(40, [&] { bus.stop = true; });
  const auto failure = waitForReady(barrier, bus.clock(), milliseconds(1000), [] {});
  ASSERT_TRUE(failure.has_value());
  EXPECT_EQ(*failure, "stop signal before all participants were ready");
  EXPECT_EQ(bus.elapsed.count(), 40);
}

TEST(WaitForSyncsTest, ReturnsWhenEverySyncOfTheFrameIsIn) {
  LockstepBarrier barrier({"a", "b"});
  FakeBus bus;
  bus.at(5, [&] { barrier.onSync("a", 7); });
  bus.at(250, [&] { barrier.onSync("b", 7); });
  EXPECT_FALSE(waitForSyncs(barrier, 7, bus.clock(), milliseconds(5000)).has_value());
  // the pump waits at most 100 ms at a time, so a stop is seen soon
  EXPECT_EQ(bus.elapsed.count(), 300);
}

TEST(WaitForSyncsTest, AlreadySyncedNeedsNoPump) {
  LockstepBarrier barrier({"a"});
  barrier.onSync("a", 3);
  FakeBus bus;
  EXPECT_FALSE(waitForSyncs(barrier, 3, bus.clock(), milliseconds(10)).has_value());
  EXPECT_EQ(bus.pumps, 0);
}

TEST(WaitForSyncsTest, TheDeadlineNamesTheLateParticipantAndTheFrame) {
  LockstepBarrier barrier({"fast", "slowpoke"});
  FakeBus bus;
  bus.at(1, [&] { barrier.onSync("fast", 30); });
  const auto failure = waitForSyncs(barrier, 30, bus.clock(), milliseconds(500));
  ASSERT_TRUE(failure.has_value());
  EXPECT_EQ(*failure, "participant(s) slowpoke missed the 500 ms deadline for frame 30");
  // the last pump ends exactly at the deadline; one more (1 ms) passes it
  EXPECT_EQ(bus.elapsed.count(), 501);
}

TEST(WaitForSyncsTest, AStopEndsTheRunNormally) {
  LockstepBarrier barrier({"a"});
  FakeBus bus;
  bus.at(150, [&] { bus.stop = true; });
  EXPECT_FALSE(waitForSyncs(barrier, 0, bus.clock(), milliseconds(5000)).has_value());
  EXPECT_EQ(bus.elapsed.count(), 200);
}

TEST(PumpUntilTest, PumpsUntilTheTimeIsReached) {
  FakeBus bus;
  int delivered = 0;
  bus.at(10, [&] { ++delivered; });
  pumpUntil(bus.clock(), bus.start + milliseconds(17));
  EXPECT_EQ(bus.elapsed.count(), 17);
  EXPECT_EQ(delivered, 1);
  pumpUntil(bus.clock(), bus.start + milliseconds(5));  // already past: no pump
  EXPECT_EQ(bus.elapsed.count(), 17);
}

}  // namespace
}  // namespace navbench::simnode
