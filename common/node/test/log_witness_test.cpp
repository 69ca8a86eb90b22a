#include "navbench/node/log_witness.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <chrono>
#include <fstream>
#include <string>

namespace navbench::node {
namespace {

std::string tempPath() {
  return std::string(::testing::TempDir()) + "/witness_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".lcmlog";
}

void appendBytes(const std::string& path, std::int64_t count) {
  std::ofstream(path, std::ios::app) << std::string(static_cast<std::size_t>(count), 'x');
}

TEST(LogWitness, EventBytesFollowTheLogFormat) {
  // 28 header bytes + "X" + 100 payload bytes, as lcm-logger wrote in a measured run
  EXPECT_EQ(LogWitness::eventBytes(1, 100), 129);
}

using std::chrono::microseconds;
using std::chrono::milliseconds;

TEST(LogWitness, WaitsForAllButTheAllowedLag) {
  const std::string path = tempPath();
  std::remove(path.c_str());
  appendBytes(path, 500);  // written before start: the base
  LogWitness witness(path, 2, 10);
  witness.start();
  for (int i = 0; i < 5; ++i) witness.observed(4, 96);  // 5 events of 128 bytes
  // may lag 2 messages: the log must hold 3 * 128 bytes beyond the base
  EXPECT_EQ(witness.shortfallBytes(), 384);
  int nudges = 0;
  const auto nudge = [&nudges](const std::string&) { ++nudges; };
  EXPECT_FALSE(witness.waitCaughtUp(microseconds(100000), milliseconds(5), nudge).caught_up);
  appendBytes(path, 373);  // 11 bytes short: beyond the 10 bytes of slack
  EXPECT_FALSE(witness.waitCaughtUp(microseconds(100000), milliseconds(5), nudge).caught_up);
  EXPECT_EQ(nudges, 0);  // the nudge interval (100 ms) never passed
  appendBytes(path, 1);
  const auto outcome = witness.waitCaughtUp(microseconds(100000), milliseconds(5), nudge);
  EXPECT_TRUE(outcome.caught_up);
  EXPECT_EQ(outcome.nudges, 0);
  EXPECT_EQ(outcome.lost_bytes, 0);
  std::remove(path.c_str());
}

TEST(LogWitness, ANudgeFlushesTheTail) {
  // The logger holds the observed event in its buffer; the nudge's write flushes it and
  // then the nudge itself (here on the second nudge: the first was dropped).
  const std::string path = tempPath();
  std::remove(path.c_str());
  LogWitness witness(path, 0, 0);
  witness.start();
  witness.observed(1, 71);  // one event of 100 bytes
  int nudges = 0;
  const auto outcome =
      witness.waitCaughtUp(microseconds(300), milliseconds(10000), [&](const std::string& token) {
        if (++nudges == 2) {
          appendBytes(path, 100);
          std::ofstream(path, std::ios::app) << "heartbeat " << token;
        }
      });
  EXPECT_TRUE(outcome.caught_up);
  EXPECT_EQ(outcome.nudges, 2);
  EXPECT_EQ(outcome.lost_bytes, 0);
  std::remove(path.c_str());
}

TEST(LogWitness, BytesTheLoggerNeverWroteAreCountedLostAndForgotten) {
  const std::string path = tempPath();
  std::remove(path.c_str());
  // 16 bytes of slack cover the estimate's error (the 10 bytes before the token)
  LogWitness witness(path, 0, 16);
  witness.start();
  witness.observed(1, 71);  // 100 bytes
  witness.observed(1, 171);  // 200 bytes: the logger dropped this one
  appendBytes(path, 100);
  std::string sent;
  const auto nudge = [&](const std::string& token) {
    sent = "heartbeat " + token;
    std::ofstream(path, std::ios::app) << sent;
  };
  const auto first = witness.waitCaughtUp(microseconds(300), milliseconds(10000), nudge);
  EXPECT_TRUE(first.caught_up);
  EXPECT_EQ(first.nudges, 1);
  // 300 bytes seen, the token starts 100 + 10 bytes into the file: about 190 lost (the
  // nudge's own header before the token makes it an estimate)
  EXPECT_EQ(first.lost_bytes, 190);
  EXPECT_EQ(witness.lostBytes(), 190);
  // The nudge is seen on the bus later; from here the accounting follows the file again.
  witness.observed(0, sent.size() - 28);
  witness.observed(1, 71);
  appendBytes(path, 100);
  int more = 0;
  const auto second = witness.waitCaughtUp(microseconds(300), milliseconds(10000),
                                           [&](const std::string&) { ++more; });
  EXPECT_TRUE(second.caught_up);
  EXPECT_EQ(more, 0);
  EXPECT_EQ(witness.lostBytes(), 190);
  std::remove(path.c_str());
}

TEST(LogWitness, AFileThatStopsGrowingIsAStallEvenWhenNudged) {
  const std::string path = tempPath();
  std::remove(path.c_str());
  LogWitness witness(path, 0, 0);
  witness.start();
  witness.observed(1, 71);
  int nudges = 0;
  const auto outcome = witness.waitCaughtUp(microseconds(1000), milliseconds(20),
                                            [&](const std::string&) { ++nudges; });
  EXPECT_FALSE(outcome.caught_up);
  EXPECT_GE(nudges, 1);
  EXPECT_EQ(outcome.nudges, nudges);
  EXPECT_EQ(witness.shortfallBytes(), 100);
}

TEST(LogWitness, NothingToWaitForWithinTheLag) {
  LogWitness witness("/nonexistent/log", 30);
  witness.start();
  witness.observed(8, 1000);
  int nudges = 0;
  EXPECT_TRUE(witness.waitCaughtUp(microseconds(1), milliseconds(1),
                                   [&](const std::string&) { ++nudges; })
                  .caught_up);
  EXPECT_EQ(nudges, 0);
}

}  // namespace
}  // namespace navbench::node
