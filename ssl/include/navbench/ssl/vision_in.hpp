#pragma once
// SSL-Vision packets -> navbench vision frames (--client and `navbench-ssl-log --to lcm`).
//
// Time base (docs/ssl_protocols.md, "Time bases"): a packet's sim time is its *receive*
// time on one local clock, shifted so the first packet is at TimeBaseConfig::first_utime_s:
//   utime         = receive time - first receive time + first_utime_s
//   capture_utime = utime - (t_sent - t_capture)
// Only the difference t_sent - t_capture of one packet is used, so the sender's clock may
// be anything (UNIX time, a simulator's own time) and need not agree with ours; the vision
// and referee packets share the one receive clock. With origin = absolute the receive time
// is taken as sim time as it is (SSL logs written by navbench, whose receive times are
// sim time).
//
// Cameras: each SSL packet is one camera's view. CameraMerger combines the packets of the
// cameras into one navbench frame: a frame is complete when every camera heard from in
// the last camera_timeout_s has contributed; a camera that sends again before that, or a
// wait beyond max_wait_s, publishes what there is.

#include <cstdint>
#include <optional>
#include <set>
#include <vector>

#include "navbench/ssl/config.hpp"
#include "navbench/ssl/types.hpp"
#include "ssl_vision_detection.pb.h"

namespace navbench::ssl {

/// Anything farther out than this from the centre is no position on any field, only a
/// corrupt number (the largest field is 13.4 m x 10.4 m with its boundary).
constexpr double kMaxAbsPosition_m = 100.0;
/// SSL robot ids are the 16 patterns 0..15.
constexpr int kMaxRobotId = 15;

class TimeBase {
 public:
  explicit TimeBase(TimeBaseConfig config) : config_(config) {}
  /// Sim time (us) of a packet received at `receive_us` (one local clock, us). Never
  /// decreases: a receive time before the previous one gets the previous sim time.
  std::int64_t utimeAt(std::int64_t receive_us);

 private:
  TimeBaseConfig config_;
  std::optional<std::int64_t> origin_us_;
  std::int64_t last_utime_ = 0;
};

/// One camera's detections, checked, in navbench units and sim time.
struct CameraPacket {
  int camera_id = 0;
  std::int64_t receive_utime = 0;
  std::int64_t capture_utime = 0;
  std::vector<RobotSighting> robots;
  std::vector<BallSighting> balls;
};

/// Checks and converts one detection frame received at sim time `receive_utime`. A frame
/// with one impossible value (not finite, off any field, robot id > 15, bad timestamps) is
/// rejected as a whole: nullopt, with the reason in `problems`. Robots without an id or an
/// orientation are dropped with a problem each; the rest of the frame is kept.
std::optional<CameraPacket> readDetection(const sslproto::SSL_DetectionFrame& frame,
                                          std::int64_t receive_utime, const TimeBaseConfig& time,
                                          std::vector<Problem>& problems);

class CameraMerger {
 public:
  explicit CameraMerger(CameraMergeConfig config) : config_(config) {}

  /// Adds one camera's packet; returns the frames it completes (0, 1 or 2: an incomplete
  /// older group and then the new one), numbered 0, 1, 2, ...
  std::vector<VisionFrame> add(CameraPacket packet);
  /// The pending frame, if it has waited max_wait_s by `now_utime` (or always, with
  /// `force`): for a quiet moment and for the end of a log.
  std::optional<VisionFrame> flush(std::int64_t now_utime, bool force = false);
  bool pending() const { return !group_.empty(); }

 private:
  struct Seen {
    int camera_id;
    std::int64_t receive_utime;
  };
  VisionFrame merge();
  bool groupComplete() const;

  CameraMergeConfig config_;
  std::vector<CameraPacket> group_;
  std::vector<Seen> cameras_;  // last packet time of each camera heard from
  std::int64_t next_frame_ = 0;
};

}  // namespace navbench::ssl
