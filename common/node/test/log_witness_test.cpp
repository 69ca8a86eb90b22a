#include "navbench/node/log_witness.hpp"

#include <gtest/gtest.h>

#include <cstdio>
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

TEST(LogWitness, WaitsForAllButTheAllowedLag) {
  const std::string path = tempPath();
  std::remove(path.c_str());
  appendBytes(path, 500);  // written before start: the base
  LogWitness witness(path, 2, 10);
  witness.start();
  for (int i = 0; i < 5; ++i) witness.observed(4, 96);  // 5 events of 128 bytes
  // may lag 2 messages: the log must hold 3 * 128 bytes beyond the base
  EXPECT_EQ(witness.shortfallBytes(), 384);
  EXPECT_FALSE(witness.waitCaughtUp(std::chrono::milliseconds(5)));
  appendBytes(path, 373);  // 11 bytes short: beyond the 10 bytes of slack
  EXPECT_FALSE(witness.waitCaughtUp(std::chrono::milliseconds(5)));
  appendBytes(path, 1);
  EXPECT_TRUE(witness.waitCaughtUp(std::chrono::milliseconds(5)));
  std::remove(path.c_str());
}

TEST(LogWitness, NothingToWaitForWithinTheLag) {
  LogWitness witness("/nonexistent/log", 30);
  witness.start();
  witness.observed(8, 1000);
  EXPECT_TRUE(witness.waitCaughtUp(std::chrono::milliseconds(1)));
}

}  // namespace
}  // namespace navbench::node
