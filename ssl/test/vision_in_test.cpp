// SSL detections -> navbench frames: the time base, the checks and the camera merge.

#include "navbench/ssl/vision_in.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace navbench;
using namespace navbench::ssl;

sslproto::SSL_DetectionRobot robot(std::uint32_t id, float x_mm, float y_mm, float confidence) {
  sslproto::SSL_DetectionRobot r;
  r.set_confidence(confidence);
  r.set_robot_id(id);
  r.set_x(x_mm);
  r.set_y(y_mm);
  r.set_orientation(0.5F);
  r.set_pixel_x(0.0F);
  r.set_pixel_y(0.0F);
  return r;
}

sslproto::SSL_DetectionFrame detection(std::uint32_t camera, double t_capture, double t_sent) {
  sslproto::SSL_DetectionFrame f;
  f.set_frame_number(1);
  f.set_camera_id(camera);
  f.set_t_capture(t_capture);
  f.set_t_sent(t_sent);
  return f;
}

TEST(TimeBase, FirstPacketIsTheOriginAndTimeNeverRunsBack) {
  TimeBase time(TimeBaseConfig{});
  EXPECT_EQ(time.utimeAt(5000000), 1000000);  // first_utime_s = 1 s
  EXPECT_EQ(time.utimeAt(5016667), 1016667);
  EXPECT_EQ(time.utimeAt(5010000), 1016667);  // an earlier receive time does not go back
  TimeBaseConfig absolute;
  absolute.origin = TimeOrigin::kAbsolute;
  TimeBase same(absolute);
  EXPECT_EQ(same.utimeAt(123456), 123456);
}

TEST(ReadDetection, MillimetresAndTheSendersLatency) {
  sslproto::SSL_DetectionFrame f = detection(3, 1700000000.000, 1700000000.035);
  *f.add_robots_blue() = robot(4, 1500.0F, -250.0F, 0.75F);
  *f.add_robots_yellow() = robot(4, -1000.0F, 0.0F, 1.0F);
  auto* ball = f.add_balls();
  ball->set_confidence(0.5F);
  ball->set_x(100.0F);
  ball->set_y(-200.0F);
  ball->set_z(21.5F);
  ball->set_pixel_x(0.0F);
  ball->set_pixel_y(0.0F);
  std::vector<Problem> problems;
  const auto packet = readDetection(f, 2000000, TimeBaseConfig{}, problems);
  ASSERT_TRUE(packet);
  EXPECT_TRUE(problems.empty());
  EXPECT_EQ(packet->camera_id, 3);
  EXPECT_EQ(packet->receive_utime, 2000000);
  // Only t_sent - t_capture of the sender is used: 35 ms (to double precision of UNIX time).
  EXPECT_NEAR(static_cast<double>(packet->capture_utime), 1965000.0, 1.0);
  ASSERT_EQ(packet->robots.size(), 2U);
  EXPECT_EQ(packet->robots[0].team, Team::kBlue);
  EXPECT_DOUBLE_EQ(packet->robots[0].position_m.x(), 1.5);
  EXPECT_DOUBLE_EQ(packet->robots[0].position_m.y(), -0.25);
  EXPECT_NEAR(packet->robots[0].theta_rad, 0.5, 1e-7);
  EXPECT_EQ(packet->robots[1].team, Team::kYellow);
  ASSERT_EQ(packet->balls.size(), 1U);
  EXPECT_NEAR(packet->balls[0].position_m.y(), -0.2, 1e-9);
  EXPECT_NEAR(packet->balls[0].z_m, 0.0215, 1e-9);
}

TEST(ReadDetection, ImpossibleValuesRejectTheWholeFrame) {
  struct Case {
    const char* kind;
    sslproto::SSL_DetectionFrame frame;
  };
  std::vector<Case> cases;
  auto with = [&](const char* kind, auto edit) {
    sslproto::SSL_DetectionFrame f = detection(0, 10.0, 10.01);
    *f.add_robots_blue() = robot(1, 0.0F, 0.0F, 1.0F);
    edit(f);
    cases.push_back({kind, f});
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  with("vision:not_finite", [&](auto& f) { f.mutable_robots_blue(0)->set_x(nan); });
  with("vision:not_finite", [&](auto& f) { f.mutable_robots_blue(0)->set_orientation(nan); });
  with("vision:out_of_field", [&](auto& f) { f.mutable_robots_blue(0)->set_y(1e9F); });
  with("vision:unknown_robot", [&](auto& f) { f.mutable_robots_blue(0)->set_robot_id(20); });
  with("vision:bad_timestamps", [&](auto& f) { f.set_t_sent(9.0); });
  with("vision:bad_timestamps", [&](auto& f) { f.set_t_sent(12.0); });  // 2 s > max_latency_s
  with("vision:bad_timestamps", [&](auto& f) { f.set_t_capture(std::nan("")); });
  with("vision:not_finite", [&](auto& f) {
    auto* b = f.add_balls();
    b->set_confidence(1.0F);
    b->set_x(nan);
    b->set_y(0.0F);
    b->set_pixel_x(0.0F);
    b->set_pixel_y(0.0F);
  });
  for (const Case& c : cases) {
    std::vector<Problem> problems;
    EXPECT_FALSE(readDetection(c.frame, 2000000, TimeBaseConfig{}, problems)) << c.kind;
    ASSERT_EQ(problems.size(), 1U) << c.kind;
    EXPECT_EQ(problems[0].kind, c.kind);
  }
  std::vector<Problem> problems;
  EXPECT_FALSE(readDetection(detection(0, 10.0, 10.5), 100000, TimeBaseConfig{}, problems));
  EXPECT_EQ(problems.at(0).kind, "vision:negative_time");  // 0.1 s - 0.5 s latency
}

TEST(ReadDetection, UnidentifiedRobotsAreDroppedAndDuplicatesMerged) {
  sslproto::SSL_DetectionFrame f = detection(0, 10.0, 10.01);
  *f.add_robots_blue() = robot(1, 0.0F, 0.0F, 0.4F);
  *f.add_robots_blue() = robot(1, 100.0F, 0.0F, 0.9F);  // the same pattern, more confident
  auto* anonymous = f.add_robots_yellow();
  *anonymous = robot(2, 0.0F, 0.0F, 1.0F);
  anonymous->clear_robot_id();
  std::vector<Problem> problems;
  const auto packet = readDetection(f, 2000000, TimeBaseConfig{}, problems);
  ASSERT_TRUE(packet);
  ASSERT_EQ(packet->robots.size(), 1U);
  EXPECT_DOUBLE_EQ(packet->robots[0].position_m.x(), 0.1);
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_EQ(problems[0].kind, "vision:robot_unidentified");
}

CameraPacket camera(int id, std::int64_t t, std::vector<RobotSighting> robots = {},
                    std::vector<BallSighting> balls = {}) {
  return CameraPacket{id, t, t - 10000, std::move(robots), std::move(balls)};
}

TEST(CameraMerger, OneCameraGivesOneFramePerPacket) {
  CameraMerger merger(CameraMergeConfig{});
  for (int i = 0; i < 3; ++i) {
    const auto frames = merger.add(camera(0, 1000000 + i * 16667));
    ASSERT_EQ(frames.size(), 1U);
    EXPECT_EQ(frames[0].frame_number, i);
    EXPECT_EQ(frames[0].sent_utime, 1000000 + i * 16667);
    EXPECT_EQ(frames[0].capture_utime, 990000 + i * 16667);
  }
  EXPECT_FALSE(merger.pending());
}

TEST(CameraMerger, FourCamerasMergeOncePerRound) {
  CameraMerger merger(CameraMergeConfig{});
  std::vector<VisionFrame> frames;
  std::int64_t t = 1000000;
  for (int round = 0; round < 3; ++round) {
    for (int cam = 0; cam < 4; ++cam) {
      std::vector<RobotSighting> robots = {{Team::kBlue, cam, Vec2(cam, 0.0), 0.0, 0.5}};
      // Robot 0 is also seen by camera 1, more confidently, a little elsewhere.
      if (cam == 1) robots.push_back({Team::kBlue, 0, Vec2(0.01, 0.0), 0.0, 0.9});
      std::vector<BallSighting> balls = {{Vec2(0.02 * cam, 0.0), 0.0, 0.1 * (cam + 1)}};
      for (auto& f : merger.add(camera(cam, t, robots, balls))) frames.push_back(f);
      t += 4000;
    }
  }
  // Round 1 learns the cameras (a frame at camera 0, then 1..3 at the repeat of 0); after
  // that every camera-3 packet completes a frame of all four.
  ASSERT_GE(frames.size(), 3U);
  const VisionFrame& full = frames.back();
  ASSERT_EQ(full.robots.size(), 4U);
  EXPECT_DOUBLE_EQ(full.robots[0].position_m.x(), 0.01);  // camera 1's, more confident
  ASSERT_EQ(full.balls.size(), 1U);  // all within 0.1 m: one ball, camera 3's confidence
  EXPECT_DOUBLE_EQ(full.balls[0].confidence, 0.4);
  EXPECT_EQ(full.capture_utime, full.sent_utime - 3 * 4000 - 10000);  // the earliest capture
}

TEST(CameraMerger, ASilentCameraStopsCompletingFramesAfterItsTimeout) {
  CameraMerger merger(CameraMergeConfig{});
  merger.add(camera(0, 1000000));
  merger.add(camera(1, 1004000));
  EXPECT_EQ(merger.add(camera(0, 1020000)).size(), 1U);  // 0 and 1: complete
  // Camera 1 falls silent; each repeat of camera 0 publishes what there is.
  EXPECT_EQ(merger.add(camera(0, 1040000)).size(), 0U);  // still waiting for camera 1
  EXPECT_EQ(merger.add(camera(0, 1060000)).size(), 1U);  // the repeat: camera 0 alone
  // After camera_timeout_s (0.5 s) camera 1 is forgotten: camera 0 completes frames alone,
  // so the waiting one and the new one both go out.
  EXPECT_EQ(merger.add(camera(0, 1600000)).size(), 2U);
  EXPECT_FALSE(merger.pending());
}

TEST(CameraMerger, AWaitingFrameIsFlushedAfterMaxWait) {
  CameraMerger merger(CameraMergeConfig{});
  merger.add(camera(0, 1000000));
  merger.add(camera(1, 1004000));
  merger.add(camera(0, 1020000));  // complete
  merger.add(camera(0, 1030000));  // waits for camera 1
  EXPECT_TRUE(merger.pending());
  EXPECT_FALSE(merger.flush(1050000));  // 20 ms < max_wait_s
  EXPECT_TRUE(merger.flush(1070000));
  EXPECT_FALSE(merger.pending());
}

}  // namespace
