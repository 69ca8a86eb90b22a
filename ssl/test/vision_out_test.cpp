// navbench vision -> SSL detections and geometry, with hand-computed numbers.

#include "navbench/ssl/vision_out.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace navbench;
using namespace navbench::ssl;

VisionFrame sampleFrame() {
  VisionFrame frame;
  frame.frame_number = 77;
  frame.sent_utime = 2000000;     // 2.0 s
  frame.capture_utime = 1965000;  // 35 ms earlier
  frame.robots.push_back({Team::kBlue, 3, Vec2(1.2345, -0.5), 0.7, 0.9});
  frame.robots.push_back({Team::kYellow, 10, Vec2(-4.0, 2.0), -3.0, 1.0});
  frame.balls.push_back({Vec2(0.1, 0.2), 0.05, 0.8});
  return frame;
}

TEST(DetectionEncoder, MetresBecomeMillimetresAndTimesSeconds) {
  DetectionEncoding settings;
  settings.camera_id = 2;
  DetectionEncoder encoder(settings, FieldGeometry::divisionB());
  const sslproto::SSL_WrapperPacket packet = encoder.detectionPacket(sampleFrame(), 1.7e9);
  ASSERT_TRUE(packet.IsInitialized());
  EXPECT_EQ(packet.source(), sslproto::SSL_SOURCE_OTHER);
  const auto& d = packet.detection();
  EXPECT_EQ(d.frame_number(), 77U);
  EXPECT_EQ(d.camera_id(), 2U);
  EXPECT_DOUBLE_EQ(d.t_sent(), 2.0);  // sim clock: the unix time given is ignored
  EXPECT_DOUBLE_EQ(d.t_capture(), 1.965);
  ASSERT_EQ(d.robots_blue_size(), 1);
  ASSERT_EQ(d.robots_yellow_size(), 1);
  const auto& blue = d.robots_blue(0);
  EXPECT_EQ(blue.robot_id(), 3U);
  EXPECT_FLOAT_EQ(blue.x(), 1234.5F);
  EXPECT_FLOAT_EQ(blue.y(), -500.0F);
  EXPECT_FLOAT_EQ(blue.orientation(), 0.7F);
  EXPECT_FLOAT_EQ(blue.confidence(), 0.9F);
  EXPECT_FLOAT_EQ(blue.height(), 150.0F);
  // Virtual camera, 100 px/m, image from (-4.8, 3.3) m: (1.2345 + 4.8) * 100, (3.3 + 0.5) * 100.
  EXPECT_NEAR(blue.pixel_x(), 603.45, 1e-3);
  EXPECT_NEAR(blue.pixel_y(), 380.0, 1e-3);
  EXPECT_FLOAT_EQ(d.robots_yellow(0).x(), -4000.0F);
  EXPECT_FLOAT_EQ(d.robots_yellow(0).pixel_x(), 80.0F);
  EXPECT_FLOAT_EQ(d.robots_yellow(0).pixel_y(), 130.0F);
  ASSERT_EQ(d.balls_size(), 1);
  EXPECT_FLOAT_EQ(d.balls(0).x(), 100.0F);
  EXPECT_FLOAT_EQ(d.balls(0).y(), 200.0F);
  EXPECT_FLOAT_EQ(d.balls(0).z(), 50.0F);
  EXPECT_FLOAT_EQ(d.balls(0).confidence(), 0.8F);
}

TEST(DetectionEncoder, UnixClockIsSimTimePlusTheFirstFramesOffset) {
  DetectionEncoding settings;
  settings.clock = VisionClock::kUnix;
  DetectionEncoder encoder(settings, FieldGeometry::divisionB());
  VisionFrame frame = sampleFrame();
  encoder.detection(frame, 1000.5);  // sent at 2.0 s of sim time: offset 998.5 s
  EXPECT_DOUBLE_EQ(encoder.clockOffsetSeconds(), 998.5);
  frame.sent_utime = 3000000;
  frame.capture_utime = 2990000;
  const auto d = encoder.detection(frame, 5000.0);  // later wall times do not move it
  EXPECT_DOUBLE_EQ(d.t_sent(), 1001.5);
  EXPECT_DOUBLE_EQ(d.t_capture(), 1001.49);
}

TEST(DetectionEncoder, ConfidenceIsClampedAndFrameNumbersWrap) {
  DetectionEncoder encoder(DetectionEncoding{}, FieldGeometry::divisionB());
  VisionFrame frame = sampleFrame();
  frame.frame_number = (std::int64_t{1} << 32) + 5;
  frame.robots[0].confidence = 1.5;
  const auto d = encoder.detection(frame, 0.0);
  EXPECT_EQ(d.frame_number(), 5U);
  EXPECT_FLOAT_EQ(d.robots_blue(0).confidence(), 1.0F);
}

TEST(Geometry, DivisionBInMillimetres) {
  const sslproto::SSL_GeometryData g = geometryData(FieldGeometry::divisionB());
  ASSERT_TRUE(g.IsInitialized());
  const auto& f = g.field();
  EXPECT_EQ(f.field_length(), 9000);
  EXPECT_EQ(f.field_width(), 6000);
  EXPECT_EQ(f.goal_width(), 1000);
  EXPECT_EQ(f.goal_depth(), 180);
  EXPECT_EQ(f.boundary_width(), 300);
  EXPECT_EQ(f.boundary_width_goal_line(), 300);
  EXPECT_EQ(f.penalty_area_depth(), 1000);
  EXPECT_EQ(f.penalty_area_width(), 2000);
  EXPECT_EQ(f.center_circle_radius(), 500);
  EXPECT_EQ(f.line_thickness(), 10);
  EXPECT_FLOAT_EQ(f.ball_radius(), 21.5F);
  EXPECT_FLOAT_EQ(f.max_robot_radius(), 90.0F);
  ASSERT_EQ(f.field_lines_size(), 12);
  ASSERT_EQ(f.field_arcs_size(), 1);
  EXPECT_FLOAT_EQ(f.field_arcs(0).radius(), 500.0F);
  bool found_stretch = false;
  for (const auto& line : f.field_lines()) {
    if (line.type() == sslproto::LeftPenaltyStretch) {
      found_stretch = true;
      EXPECT_FLOAT_EQ(line.p1().x(), -3500.0F);  // -4.5 m + 1.0 m depth
      EXPECT_FLOAT_EQ(line.p1().y(), -1000.0F);
      EXPECT_FLOAT_EQ(line.p2().y(), 1000.0F);
    }
    if (line.type() == sslproto::TopTouchLine) {
      EXPECT_FLOAT_EQ(line.p1().y(), 3000.0F);
      EXPECT_FLOAT_EQ(line.p2().x(), 4500.0F);
    }
  }
  EXPECT_TRUE(found_stretch);
}

TEST(Geometry, DivisionA) {
  const sslproto::SSL_GeometryData data = geometryData(FieldGeometry::divisionA());
  const auto& f = data.field();
  EXPECT_EQ(f.field_length(), 12000);
  EXPECT_EQ(f.field_width(), 9000);
  EXPECT_EQ(f.goal_width(), 1800);
  EXPECT_EQ(f.penalty_area_depth(), 1800);
  EXPECT_EQ(f.penalty_area_width(), 3600);
  const auto packet = geometryPacket(FieldGeometry::divisionA());
  EXPECT_TRUE(packet.has_geometry());
  EXPECT_FALSE(packet.has_detection());
}

}  // namespace
