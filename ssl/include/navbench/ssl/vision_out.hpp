#pragma once
// navbench vision -> SSL-Vision packets (--serve and `navbench-ssl-log --to ssl`).
//
// Units: navbench's metres become the league's millimetres; angles stay radians.
// Time: t_capture = capture_utime and t_sent = sent_utime, in seconds of sim time
// (DetectionEncoding::clock = sim), or moved by one fixed offset to UNIX time (unix).
// Pixels: a virtual overhead camera whose image covers the field with its boundary at
// DetectionEncoding::pixels_per_m, x to the right, image y down (the field's -y).

#include <optional>

#include "navbench/common/field.hpp"
#include "navbench/ssl/config.hpp"
#include "navbench/ssl/types.hpp"
#include "ssl_vision_wrapper.pb.h"

namespace navbench::ssl {

/// Field markings are 10 mm wide (SSL rules, "Field Markings").
constexpr int kLineThickness_mm = 10;

class DetectionEncoder {
 public:
  DetectionEncoder(DetectionEncoding settings, FieldGeometry field);

  /// One camera's detection of the whole frame. `unix_now_s` (UNIX time, s) fixes the
  /// offset of the unix clock at the first frame; the sim clock ignores it.
  sslproto::SSL_DetectionFrame detection(const VisionFrame& frame, double unix_now_s);
  sslproto::SSL_WrapperPacket detectionPacket(const VisionFrame& frame, double unix_now_s);

  /// Seconds added to sim time to give t_capture/t_sent (0 for the sim clock).
  double clockOffsetSeconds() const { return offset_s_.value_or(0.0); }

 private:
  void pixel(const Vec2& position_m, float& pixel_x, float& pixel_y) const;

  DetectionEncoding settings_;
  FieldGeometry field_;
  std::optional<double> offset_s_;
};

/// The field as SSL_GeometryData: sizes in mm, the standard lines and the centre circle.
sslproto::SSL_GeometryData geometryData(const FieldGeometry& field);
sslproto::SSL_WrapperPacket geometryPacket(const FieldGeometry& field);

}  // namespace navbench::ssl
