#include "navbench/ssl/vision_out.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace navbench::ssl {

namespace {

constexpr double kMmPerM = 1000.0;

int mm(double metres) { return static_cast<int>(std::lround(metres * kMmPerM)); }

void setVector(sslproto::Vector2f* out, double x_m, double y_m) {
  out->set_x(static_cast<float>(x_m * kMmPerM));
  out->set_y(static_cast<float>(y_m * kMmPerM));
}

void addLine(sslproto::SSL_GeometryFieldSize& size, const char* name,
             sslproto::SSL_FieldShapeType type, double x1_m, double y1_m, double x2_m,
             double y2_m) {
  sslproto::SSL_FieldLineSegment* line = size.add_field_lines();
  line->set_name(name);
  setVector(line->mutable_p1(), x1_m, y1_m);
  setVector(line->mutable_p2(), x2_m, y2_m);
  line->set_thickness(static_cast<float>(kLineThickness_mm));
  line->set_type(type);
}

void addLines(sslproto::SSL_GeometryFieldSize& size, const FieldGeometry& f) {
  const double hl = f.halfLength();
  const double hw = f.halfWidth();
  const double hd = f.defense_width_m / 2.0;
  const double d = f.defense_depth_m;
  using sslproto::SSL_FieldShapeType;
  addLine(size, "TopTouchLine", sslproto::TopTouchLine, -hl, hw, hl, hw);
  addLine(size, "BottomTouchLine", sslproto::BottomTouchLine, -hl, -hw, hl, -hw);
  addLine(size, "LeftGoalLine", sslproto::LeftGoalLine, -hl, -hw, -hl, hw);
  addLine(size, "RightGoalLine", sslproto::RightGoalLine, hl, -hw, hl, hw);
  addLine(size, "HalfwayLine", sslproto::HalfwayLine, 0.0, -hw, 0.0, hw);
  addLine(size, "CenterLine", sslproto::CenterLine, -hl, 0.0, hl, 0.0);
  addLine(size, "LeftPenaltyStretch", sslproto::LeftPenaltyStretch, -hl + d, -hd, -hl + d, hd);
  addLine(size, "RightPenaltyStretch", sslproto::RightPenaltyStretch, hl - d, -hd, hl - d, hd);
  addLine(size, "LeftFieldLeftPenaltyStretch", sslproto::LeftFieldLeftPenaltyStretch, -hl, -hd,
          -hl + d, -hd);
  addLine(size, "LeftFieldRightPenaltyStretch", sslproto::LeftFieldRightPenaltyStretch, -hl, hd,
          -hl + d, hd);
  addLine(size, "RightFieldLeftPenaltyStretch", sslproto::RightFieldLeftPenaltyStretch, hl, -hd,
          hl - d, -hd);
  addLine(size, "RightFieldRightPenaltyStretch", sslproto::RightFieldRightPenaltyStretch, hl, hd,
          hl - d, hd);
}

}  // namespace

DetectionEncoder::DetectionEncoder(DetectionEncoding settings, FieldGeometry field)
    : settings_(settings), field_(std::move(field)) {
  if (settings_.clock == VisionClock::kSim) offset_s_ = 0.0;
}

void DetectionEncoder::pixel(const Vec2& position_m, float& pixel_x, float& pixel_y) const {
  const double k = settings_.pixels_per_m;
  pixel_x =
      static_cast<float>((position_m.x() + field_.halfLength() + field_.boundary_width_m) * k);
  pixel_y = static_cast<float>((field_.halfWidth() + field_.boundary_width_m - position_m.y()) * k);
}

sslproto::SSL_DetectionFrame DetectionEncoder::detection(const VisionFrame& frame,
                                                         double unix_now_s) {
  const double sent_s = utimeToSeconds(frame.sent_utime);
  if (!offset_s_) offset_s_ = unix_now_s - sent_s;
  sslproto::SSL_DetectionFrame out;
  // frame_number is uint32 on the wire: it wraps after 2^32 frames (2.3 years at 60 Hz).
  out.set_frame_number(static_cast<std::uint32_t>(frame.frame_number));
  out.set_t_capture(utimeToSeconds(frame.capture_utime) + *offset_s_);
  out.set_t_sent(sent_s + *offset_s_);
  out.set_camera_id(static_cast<std::uint32_t>(settings_.camera_id));
  for (const BallSighting& ball : frame.balls) {
    sslproto::SSL_DetectionBall* b = out.add_balls();
    b->set_confidence(static_cast<float>(std::clamp(ball.confidence, 0.0, 1.0)));
    b->set_x(static_cast<float>(ball.position_m.x() * kMmPerM));
    b->set_y(static_cast<float>(ball.position_m.y() * kMmPerM));
    b->set_z(static_cast<float>(ball.z_m * kMmPerM));
    float px = 0.0F, py = 0.0F;
    pixel(ball.position_m, px, py);
    b->set_pixel_x(px);
    b->set_pixel_y(py);
  }
  for (const RobotSighting& robot : frame.robots) {
    sslproto::SSL_DetectionRobot* r =
        robot.team == Team::kBlue ? out.add_robots_blue() : out.add_robots_yellow();
    r->set_confidence(static_cast<float>(std::clamp(robot.confidence, 0.0, 1.0)));
    r->set_robot_id(static_cast<std::uint32_t>(robot.id));
    r->set_x(static_cast<float>(robot.position_m.x() * kMmPerM));
    r->set_y(static_cast<float>(robot.position_m.y() * kMmPerM));
    r->set_orientation(static_cast<float>(robot.theta_rad));
    float px = 0.0F, py = 0.0F;
    pixel(robot.position_m, px, py);
    r->set_pixel_x(px);
    r->set_pixel_y(py);
    r->set_height(static_cast<float>(field_.robot_height_m * kMmPerM));
  }
  return out;
}

sslproto::SSL_WrapperPacket DetectionEncoder::detectionPacket(const VisionFrame& frame,
                                                              double unix_now_s) {
  sslproto::SSL_WrapperPacket packet;
  *packet.mutable_detection() = detection(frame, unix_now_s);
  // The league's list of sources has no entry for navbench.
  packet.set_source(sslproto::SSL_SOURCE_OTHER);
  return packet;
}

sslproto::SSL_GeometryData geometryData(const FieldGeometry& field) {
  sslproto::SSL_GeometryData data;
  sslproto::SSL_GeometryFieldSize* size = data.mutable_field();
  size->set_field_length(mm(field.length_m));
  size->set_field_width(mm(field.width_m));
  size->set_goal_width(mm(field.goal_width_m));
  size->set_goal_depth(mm(field.goal_depth_m));
  size->set_boundary_width(mm(field.boundary_width_m));
  size->set_boundary_width_goal_line(mm(field.boundary_width_m));
  size->set_penalty_area_depth(mm(field.defense_depth_m));
  size->set_penalty_area_width(mm(field.defense_width_m));
  size->set_center_circle_radius(mm(field.center_circle_radius_m));
  size->set_line_thickness(kLineThickness_mm);
  size->set_ball_radius(static_cast<float>(field.ball_radius_m * kMmPerM));
  size->set_max_robot_radius(static_cast<float>(field.robot_radius_m * kMmPerM));
  addLines(*size, field);
  sslproto::SSL_FieldCircularArc* circle = size->add_field_arcs();
  circle->set_name("CenterCircle");
  setVector(circle->mutable_center(), 0.0, 0.0);
  circle->set_radius(static_cast<float>(field.center_circle_radius_m * kMmPerM));
  circle->set_a1(0.0F);
  circle->set_a2(static_cast<float>(2.0 * std::acos(-1.0)));
  circle->set_thickness(static_cast<float>(kLineThickness_mm));
  circle->set_type(sslproto::CenterCircle);
  return data;
}

sslproto::SSL_WrapperPacket geometryPacket(const FieldGeometry& field) {
  sslproto::SSL_WrapperPacket packet;
  *packet.mutable_geometry() = geometryData(field);
  packet.set_source(sslproto::SSL_SOURCE_OTHER);
  return packet;
}

}  // namespace navbench::ssl
