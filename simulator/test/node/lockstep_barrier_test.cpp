// The lockstep bookkeeping: READY, SYNC per frame, who is late, strangers ignored.

#include "lockstep_barrier.hpp"

#include <gtest/gtest.h>

namespace navbench::simnode {
namespace {

using Names = std::vector<std::string>;

TEST(LockstepBarrierTest, ReadyOnlyOnceEveryParticipantAnnounced) {
  LockstepBarrier barrier({"coach", "planner-blue", "recorder"});
  EXPECT_FALSE(barrier.allReady());
  barrier.onReady("planner-blue");
  barrier.onReady("stranger");  // no participant: changes nothing
  EXPECT_EQ(barrier.notReady(), (Names{"coach", "recorder"}));
  barrier.onReady("coach");
  barrier.onReady("recorder");
  EXPECT_TRUE(barrier.allReady());
  EXPECT_TRUE(barrier.notReady().empty());
}

TEST(LockstepBarrierTest, AFrameIsDoneWhenEverySyncIsIn) {
  LockstepBarrier barrier({"a", "b"});
  EXPECT_EQ(barrier.lateFor(0), (Names{"a", "b"}));
  EXPECT_TRUE(barrier.onSync("b", 0));
  EXPECT_FALSE(barrier.allSynced(0));
  EXPECT_EQ(barrier.lateFor(0), (Names{"a"}));
  EXPECT_TRUE(barrier.onSync("a", 0));
  EXPECT_TRUE(barrier.allSynced(0));
  EXPECT_FALSE(barrier.allSynced(1));
}

TEST(LockstepBarrierTest, AnOldSyncDoesNotUndoANewerOne) {
  LockstepBarrier barrier({"a"});
  barrier.onSync("a", 5);
  barrier.onSync("a", 3);  // a late duplicate
  EXPECT_TRUE(barrier.allSynced(5));
  EXPECT_TRUE(barrier.allSynced(4));
  EXPECT_FALSE(barrier.allSynced(6));
}

TEST(LockstepBarrierTest, ASyncFromAStrangerIsRefused) {
  LockstepBarrier barrier({"a"});
  EXPECT_FALSE(barrier.onSync("mallory", 100));
  EXPECT_FALSE(barrier.isParticipant("mallory"));
  EXPECT_TRUE(barrier.isParticipant("a"));
  EXPECT_FALSE(barrier.allSynced(0));
}

TEST(LockstepBarrierTest, NoParticipantsMeansNothingToWaitFor) {
  LockstepBarrier barrier({});
  EXPECT_TRUE(barrier.allReady());
  EXPECT_TRUE(barrier.allSynced(1000));
}

TEST(LockstepBarrierTest, ANameGivenTwiceCountsOnce) {
  LockstepBarrier barrier({"a", "a"});
  barrier.onReady("a");
  EXPECT_TRUE(barrier.allReady());
  barrier.onSync("a", 0);
  EXPECT_TRUE(barrier.allSynced(0));
}

TEST(LockstepBarrierTest, JoinNames) {
  EXPECT_EQ(joinNames({}), "");
  EXPECT_EQ(joinNames({"a"}), "a");
  EXPECT_EQ(joinNames({"a", "b", "c"}), "a, b, c");
}

}  // namespace
}  // namespace navbench::simnode
