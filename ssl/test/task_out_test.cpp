// The task board of --serve with a scenario, and navbench_tasks.proto pinned against bytes
// written by hand from the wire format (a renumbered field cannot pass).

#include "navbench/ssl/task_out.hpp"

#include <gtest/gtest.h>

#include "wire_bytes.hpp"

namespace navbench::ssl {
namespace {

using namespace wire;  // NOLINT(google-build-using-namespace): the byte helpers

TaskOrder go(std::int64_t id, double x, double y, std::int64_t utime) {
  TaskOrder order;
  order.task_id = id;
  order.robot = RobotKey{Team::kYellow, 3};
  order.target_m = Vec2(x, y);
  order.target_theta_rad = 0.5;
  order.avoid_defense_areas = true;
  order.max_speed_mps = 2.0;
  order.utime = utime;
  return order;
}

TEST(TaskBoard, FollowsOrdersAndEndings) {
  TaskBoard board;
  EXPECT_TRUE(board.order(go(7, 1.0, 2.0, 1000000)));
  EXPECT_TRUE(board.order(go(8, 0.0, 0.0, 1000000)));
  EXPECT_TRUE(board.order(go(7, -1.0, 2.0, 2500000)));  // a target change
  auto list = board.packet(3000000, 0.0);
  EXPECT_DOUBLE_EQ(list.t_sent(), 3.0);
  ASSERT_EQ(list.tasks_size(), 2);
  const auto& seven = list.tasks(0);
  EXPECT_EQ(seven.task_id(), 7u);
  EXPECT_EQ(seven.robot().team(), sslproto::YELLOW);
  EXPECT_EQ(seven.robot().id(), 3u);
  EXPECT_FLOAT_EQ(seven.target_x(), -1.0F);
  EXPECT_DOUBLE_EQ(seven.t_issued(), 2.5);
  EXPECT_EQ(seven.target_index(), 1u);
  EXPECT_EQ(list.tasks(1).target_index(), 0u);
  TaskOrder cancel = go(8, 0.0, 0.0, 3000000);
  cancel.cancel = true;
  EXPECT_TRUE(board.order(cancel));
  EXPECT_FALSE(board.order(cancel));  // already gone
  EXPECT_TRUE(board.ended(7));
  EXPECT_FALSE(board.ended(7));
  EXPECT_EQ(board.size(), 0u);
  board.order(go(9, 0.0, 0.0, 4000000));
  board.done();
  list = board.packet(5000000, 100.0);  // the unix clock's offset moves every time
  EXPECT_DOUBLE_EQ(list.t_sent(), 105.0);
  EXPECT_TRUE(list.scenario_done());
  EXPECT_EQ(list.tasks_size(), 0);
}

TEST(TaskBoard, PacketPinnedAgainstHandWrittenBytes) {
  TaskBoard board;
  board.order(go(7, 1.0, 2.0, 1500000));
  const sslproto::NavbenchTaskList list = board.packet(2000000, 0.0);
  const std::string robot = u(1, 3) + u(2, 1);  // RobotId id=1, team=2 (YELLOW = 1)
  const std::string task = u(1, 7) + len(2, robot) + f(3, 1.0F) + f(4, 2.0F) + f(5, 0.5F) +
                           u(6, 1) + f(7, 2.0F) + d(8, 1.5) + u(9, 0);
  const std::string expected = d(1, 2.0) + len(2, task);
  EXPECT_EQ(hex(list.SerializeAsString()), hex(expected));
  sslproto::NavbenchTaskList decoded;
  ASSERT_TRUE(decoded.ParseFromString(expected));
  EXPECT_EQ(decoded.tasks(0).task_id(), 7u);
}

}  // namespace
}  // namespace navbench::ssl
