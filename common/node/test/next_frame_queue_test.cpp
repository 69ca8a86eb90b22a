#include "navbench/node/next_frame_queue.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace navbench::node {
namespace {

using Strings = std::vector<std::string>;

TEST(NextFrameQueue, TakesOnlyItemsSentBeforeTheFrameInArrivalOrder) {
  NextFrameQueue<std::string> queue;
  EXPECT_TRUE(queue.takeDue(1'000'000).empty());
  // Arrival order is not utime order: a late message of frame 100 after one of frame 200.
  queue.push(200, "b@200");
  queue.push(100, "a@100");
  queue.push(300, "c@300");
  queue.push(200, "d@200");
  EXPECT_EQ(queue.size(), 4u);
  // A frame takes what was sent strictly before it; its own frame's messages wait.
  EXPECT_EQ(queue.takeDue(100), Strings{});
  EXPECT_EQ(queue.takeDue(200), Strings{"a@100"});
  EXPECT_EQ(queue.takeDue(300), (Strings{"b@200", "d@200"}));
  EXPECT_EQ(queue.size(), 1u);
  // Taken items are gone; what stays keeps its place.
  EXPECT_EQ(queue.takeDue(300), Strings{});
  queue.push(250, "e@250");
  EXPECT_EQ(queue.takeDue(301), (Strings{"c@300", "e@250"}));
  EXPECT_TRUE(queue.empty());
}

TEST(NextFrameQueue, KeepsTheOrderAcrossKindsOfMessage) {
  // Two message kinds in one queue, as the planner holds tasks and referee states: the
  // order between kinds is the arrival order.
  // (Not variant<int, std::string>: GCC 12 with -fsanitize=address warns on it,
  // -Wmaybe-uninitialized inside basic_string, a known false positive.)
  NextFrameQueue<std::variant<int, double>> queue;
  queue.push(10, 2.5);
  queue.push(10, 7);
  queue.push(20, 4.5);
  const auto due = queue.takeDue(11);
  ASSERT_EQ(due.size(), 2u);
  EXPECT_EQ(std::get<double>(due[0]), 2.5);
  EXPECT_EQ(std::get<int>(due[1]), 7);
  EXPECT_EQ(queue.size(), 1u);
}

TEST(NextFrameQueue, HoldsMoveOnlyItems) {
  NextFrameQueue<std::unique_ptr<int>> queue;
  queue.push(-5, std::make_unique<int>(1));
  queue.push(5, std::make_unique<int>(2));
  auto due = queue.takeDue(0);  // negative utimes are times like any other
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(*due[0], 1);
  due = queue.takeDue(6);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(*due[0], 2);
}

}  // namespace
}  // namespace navbench::node
