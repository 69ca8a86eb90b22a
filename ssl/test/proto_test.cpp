// Every message of ssl/proto: encoded with every field set, it must give the bytes written
// here by hand from the wire format with the league's field numbers (wire_bytes.hpp), and
// those bytes must decode to an equal message (the C++ round trip). A renumbered field, a
// changed type (int32 vs sint64, float vs double) or a lost [packed] changes the bytes.

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "ssl_gc_referee_message.pb.h"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_control.pb.h"
#include "ssl_simulation_robot_feedback.pb.h"
#include "ssl_vision_wrapper.pb.h"
#include "wire_bytes.hpp"

namespace {

using namespace wire;
namespace sp = sslproto;

template <class Msg>
void pin(const Msg& msg, const std::string& expected) {
  ASSERT_TRUE(msg.IsInitialized()) << msg.InitializationErrorString();
  EXPECT_EQ(hex(msg.SerializeAsString()), hex(expected)) << Msg::descriptor()->name();
  Msg decoded;
  ASSERT_TRUE(decoded.ParseFromString(expected)) << Msg::descriptor()->name();
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(msg, decoded))
      << Msg::descriptor()->name() << ": " << decoded.DebugString();
}

sp::Vector2f vec2f(float x, float y) {
  sp::Vector2f v;
  v.set_x(x);
  v.set_y(y);
  return v;
}
std::string vec2fBytes(float x, float y) { return f(1, x) + f(2, y); }

sp::SSL_DetectionBall ball() {
  sp::SSL_DetectionBall b;
  b.set_confidence(0.5F);
  b.set_area(7);
  b.set_x(100.5F);
  b.set_y(-20.25F);
  b.set_z(3.0F);
  b.set_pixel_x(10.5F);
  b.set_pixel_y(20.5F);
  return b;
}
std::string ballBytes() {
  return f(1, 0.5F) + u(2, 7) + f(3, 100.5F) + f(4, -20.25F) + f(5, 3.0F) + f(6, 10.5F) +
         f(7, 20.5F);
}

sp::SSL_DetectionRobot robot(std::uint32_t id) {
  sp::SSL_DetectionRobot r;
  r.set_confidence(0.75F);
  r.set_robot_id(id);
  r.set_x(-1500.0F);
  r.set_y(250.5F);
  r.set_orientation(1.25F);
  r.set_pixel_x(300.0F);
  r.set_pixel_y(400.0F);
  r.set_height(150.0F);
  return r;
}
std::string robotBytes(std::uint32_t id) {
  return f(1, 0.75F) + u(2, id) + f(3, -1500.0F) + f(4, 250.5F) + f(5, 1.25F) + f(6, 300.0F) +
         f(7, 400.0F) + f(8, 150.0F);
}

sp::SSL_DetectionFrame frame() {
  sp::SSL_DetectionFrame fr;
  fr.set_frame_number(42);
  fr.set_t_capture(12.5);
  fr.set_t_sent(12.75);
  fr.set_t_capture_camera(12.25);
  fr.set_camera_id(1);
  *fr.add_balls() = ball();
  *fr.add_robots_yellow() = robot(3);
  *fr.add_robots_blue() = robot(4);
  return fr;
}
std::string frameBytes() {
  return u(1, 42) + d(2, 12.5) + d(3, 12.75) + u(4, 1) + len(5, ballBytes()) +
         len(6, robotBytes(3)) + len(7, robotBytes(4)) + d(8, 12.25);
}

sp::SSL_FieldLineSegment line() {
  sp::SSL_FieldLineSegment l;
  l.set_name("HalfwayLine");
  *l.mutable_p1() = vec2f(0.0F, -3000.0F);
  *l.mutable_p2() = vec2f(0.0F, 3000.0F);
  l.set_thickness(10.0F);
  l.set_type(sp::HalfwayLine);
  return l;
}
std::string lineBytes() {
  return len(1, "HalfwayLine") + len(2, vec2fBytes(0.0F, -3000.0F)) +
         len(3, vec2fBytes(0.0F, 3000.0F)) + f(4, 10.0F) + u(5, 6);
}

sp::SSL_FieldCircularArc arc() {
  sp::SSL_FieldCircularArc a;
  a.set_name("CenterCircle");
  *a.mutable_center() = vec2f(0.0F, 0.0F);
  a.set_radius(500.0F);
  a.set_a1(0.0F);
  a.set_a2(6.25F);
  a.set_thickness(10.0F);
  a.set_type(sp::CenterCircle);
  return a;
}
std::string arcBytes() {
  return len(1, "CenterCircle") + len(2, vec2fBytes(0.0F, 0.0F)) + f(3, 500.0F) + f(4, 0.0F) +
         f(5, 6.25F) + f(6, 10.0F) + u(7, 1);
}

sp::SSL_GeometryFieldSize fieldSize() {
  sp::SSL_GeometryFieldSize s;
  s.set_field_length(9000);
  s.set_field_width(6000);
  s.set_goal_width(1000);
  s.set_goal_depth(180);
  s.set_boundary_width(300);
  *s.add_field_lines() = line();
  *s.add_field_arcs() = arc();
  s.set_penalty_area_depth(1000);
  s.set_penalty_area_width(2000);
  s.set_center_circle_radius(500);
  s.set_line_thickness(10);
  s.set_goal_center_to_penalty_mark(6000);
  s.set_goal_height(155);
  s.set_ball_radius(21.5F);
  s.set_max_robot_radius(90.0F);
  s.set_boundary_width_goal_line(-1);  // int32, not sint32: ten varint bytes
  s.set_goal_substitution_area_width(250);
  return s;
}
std::string fieldSizeBytes() {
  return u(1, 9000) + u(2, 6000) + u(3, 1000) + u(4, 180) + u(5, 300) + len(6, lineBytes()) +
         len(7, arcBytes()) + u(8, 1000) + u(9, 2000) + u(10, 500) + u(11, 10) + u(12, 6000) +
         u(13, 155) + f(14, 21.5F) + f(15, 90.0F) + i(16, -1) + u(17, 250);
}

sp::SSL_GeometryCameraCalibration calibration() {
  sp::SSL_GeometryCameraCalibration c;
  c.set_camera_id(2);
  c.set_focal_length(500.0F);
  c.set_principal_point_x(320.0F);
  c.set_principal_point_y(240.0F);
  c.set_distortion(0.125F);
  c.set_q0(0.5F);
  c.set_q1(-0.5F);
  c.set_q2(0.25F);
  c.set_q3(-0.25F);
  c.set_tx(1.0F);
  c.set_ty(2.0F);
  c.set_tz(3500.0F);
  c.set_derived_camera_world_tx(4.0F);
  c.set_derived_camera_world_ty(5.0F);
  c.set_derived_camera_world_tz(6.0F);
  c.set_pixel_image_width(640);
  c.set_pixel_image_height(480);
  return c;
}
std::string calibrationBytes() {
  return u(1, 2) + f(2, 500.0F) + f(3, 320.0F) + f(4, 240.0F) + f(5, 0.125F) + f(6, 0.5F) +
         f(7, -0.5F) + f(8, 0.25F) + f(9, -0.25F) + f(10, 1.0F) + f(11, 2.0F) + f(12, 3500.0F) +
         f(13, 4.0F) + f(14, 5.0F) + f(15, 6.0F) + u(16, 640) + u(17, 480);
}

sp::SSL_GeometryData geometry() {
  sp::SSL_GeometryData g;
  *g.mutable_field() = fieldSize();
  *g.add_calib() = calibration();
  g.mutable_models();
  return g;
}
std::string geometryBytes() {
  return len(1, fieldSizeBytes()) + len(2, calibrationBytes()) + len(3, "");
}

TEST(ProtoWire, HelpersMatchLiteralBytes) {
  // RobotId{id = 3, team = BLUE}: key 0x08 (field 1 varint), 3; key 0x10 (field 2), 2.
  sp::RobotId id;
  id.set_id(3);
  id.set_team(sp::BLUE);
  EXPECT_EQ(hex(id.SerializeAsString()), "08031002");
  EXPECT_EQ(hex(u(1, 3) + u(2, 2)), "08031002");
  // Vector2f{x = 1.5}: key 0x0d (field 1 fixed32), 1.5f little-endian = 00 00 c0 3f.
  EXPECT_EQ(hex(f(1, 1.5F)), "0d0000c03f");
  EXPECT_EQ(hex(s(3, -2)), "1803");  // zigzag(-2) = 3
  EXPECT_EQ(hex(u(16, 1)),
            "8001"
            "01");
}

TEST(ProtoWire, Vision) {
  pin(vec2f(1.5F, -2.25F), vec2fBytes(1.5F, -2.25F));
  pin(ball(), ballBytes());
  pin(robot(5), robotBytes(5));
  pin(frame(), frameBytes());
  pin(line(), lineBytes());
  pin(arc(), arcBytes());
  pin(fieldSize(), fieldSizeBytes());
  pin(calibration(), calibrationBytes());
  pin(geometry(), geometryBytes());
  sp::SSL_WrapperPacket packet;
  *packet.mutable_detection() = frame();
  *packet.mutable_geometry() = geometry();
  packet.set_source(sp::SSL_SOURCE_OTHER);
  pin(packet, len(1, frameBytes()) + len(2, geometryBytes()) + u(3, 1));
  EXPECT_EQ(sp::SSL_SOURCE_GRSIM, 4);
  EXPECT_EQ(sp::SSL_SOURCE_ERFORCE_SIM, 5);
}

}  // namespace
