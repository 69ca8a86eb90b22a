#include "vision_observations.hpp"

#include <set>

#include "navbench/common/types.hpp"
#include "navbench/node/wire.hpp"

namespace navbench::coachnode {

void VisionObservations::add(const nbmsg::vision_frame_t& frame) {
  const double t_s = utimeToSeconds(frame.capture_utime);
  std::set<RobotKey> taken;
  for (const auto& d : frame.robots) {
    const auto team = node::teamFromWire(d.team);
    if (!team) continue;
    const RobotKey key{*team, d.id};
    if (!taken.insert(key).second) continue;
    std::deque<Sample>& samples = seen_[key];
    if (!samples.empty() && t_s <= samples.back().t_s) continue;
    samples.push_back({t_s, Vec2(d.x, d.y)});
    // keep the newest sample at or before the window's start, so the window is spanned
    while (samples.size() > 2 && samples[1].t_s <= t_s - config_.window_s) samples.pop_front();
  }
}

std::vector<coach::RobotObservation> VisionObservations::at(std::int64_t utime) const {
  const double now_s = utimeToSeconds(utime);
  std::vector<coach::RobotObservation> robots;
  for (const auto& [key, samples] : seen_) {
    if (samples.empty() || samples.back().t_s < now_s - config_.forget_s) continue;
    coach::RobotObservation seen;
    seen.robot = key;
    seen.position_m = samples.back().position_m;
    const Sample& first = samples.front();
    const double span_s = samples.back().t_s - first.t_s;
    // One detection alone says nothing about the speed: report it as unknown-fast, so a
    // robot just seen does not count as settled or arrived.
    seen.velocity_mps = span_s > 0.0 ? Vec2((samples.back().position_m - first.position_m) / span_s)
                                     : Vec2(1e3, 0.0);
    robots.push_back(seen);
  }
  return robots;
}

}  // namespace navbench::coachnode
