#pragma once
// Whole-message checks for the frames every node acts on (SIM_TRUTH, VISION). A frame with
// one impossible value is rejected as a whole: acting on the rest of it would let a corrupt
// frame move the lockstep (its SYNC names a frame the simulator never sent) or the tracked
// world, and then the same seed would no longer give the same run (docs/reliability.md).

#include <cmath>
#include <optional>
#include <string>

#include "nbmsg/nav_telemetry_batch_t.hpp"
#include "nbmsg/nav_telemetry_t.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/team_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace navbench::node {

// No SSL field is larger than 13.4 m x 10.4 m with its boundary: anything beyond this is
// no position on any field, only a corrupt number.
constexpr double kMaxAbsPosition_m = 100.0;
// SSL robot ids are 4-bit patterns.
constexpr int kMaxRobotId = 15;

struct FrameProblem {
  std::string kind;    // stable counter key: "not_finite", "unknown_team", ...
  std::string detail;  // what and where
};

namespace detail {

inline std::optional<FrameProblem> checkRobot(int team, int id, const char* what, double x,
                                              double y, double theta) {
  if (team != nbmsg::team_t::BLUE && team != nbmsg::team_t::YELLOW) {
    return FrameProblem{"unknown_team", std::string(what) + " robot " + std::to_string(id) +
                                            " has team " + std::to_string(team)};
  }
  if (id < 0 || id > kMaxRobotId) {
    return FrameProblem{"unknown_robot", std::string(what) + " robot id " + std::to_string(id) +
                                             " is outside 0.." + std::to_string(kMaxRobotId)};
  }
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta)) {
    return FrameProblem{"not_finite", std::string(what) + " robot " + std::to_string(id) +
                                          " has a non-finite pose"};
  }
  if (std::abs(x) > kMaxAbsPosition_m || std::abs(y) > kMaxAbsPosition_m) {
    return FrameProblem{"out_of_field", std::string(what) + " robot " + std::to_string(id) +
                                            " at (" + std::to_string(x) + ", " + std::to_string(y) +
                                            ") m"};
  }
  return std::nullopt;
}

inline std::optional<FrameProblem> checkPoint(const char* what, double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    return FrameProblem{"not_finite", std::string(what) + " is not finite"};
  }
  if (std::abs(x) > kMaxAbsPosition_m || std::abs(y) > kMaxAbsPosition_m) {
    return FrameProblem{"out_of_field", std::string(what) + " at (" + std::to_string(x) + ", " +
                                            std::to_string(y) + ") m"};
  }
  return std::nullopt;
}

}  // namespace detail

// nullopt: the frame can be acted on. (Negative utime is rejected by Bus already.)
inline std::optional<FrameProblem> checkTruth(const nbmsg::sim_truth_t& truth) {
  if (truth.frame_number < 0) {
    return FrameProblem{"negative_frame", "frame " + std::to_string(truth.frame_number)};
  }
  for (const auto& r : truth.robots) {
    if (auto p = detail::checkRobot(r.team, r.id, "SIM_TRUTH", r.x, r.y, r.theta)) return p;
    if (!std::isfinite(r.vx) || !std::isfinite(r.vy) || !std::isfinite(r.omega) ||
        !std::isfinite(r.tilt)) {
      return FrameProblem{"not_finite",
                          "SIM_TRUTH robot " + std::to_string(r.id) + " has a non-finite twist"};
    }
  }
  if (auto p = detail::checkPoint("SIM_TRUTH ball", truth.ball.x, truth.ball.y)) return p;
  if (!std::isfinite(truth.ball.z) || !std::isfinite(truth.ball.vx) ||
      !std::isfinite(truth.ball.vy) || !std::isfinite(truth.ball.vz)) {
    return FrameProblem{"not_finite", "SIM_TRUTH ball state is not finite"};
  }
  return std::nullopt;
}

inline std::optional<FrameProblem> checkVision(const nbmsg::vision_frame_t& frame) {
  if (frame.frame_number < 0 || frame.capture_utime < 0) {
    return FrameProblem{"negative_time", "VISION frame " + std::to_string(frame.frame_number) +
                                             " captured at " + std::to_string(frame.capture_utime) +
                                             " us"};
  }
  for (const auto& d : frame.robots) {
    if (auto p = detail::checkRobot(d.team, d.id, "VISION", d.x, d.y, d.theta)) return p;
    if (!std::isfinite(d.confidence)) {
      return FrameProblem{"not_finite",
                          "VISION robot " + std::to_string(d.id) + " has a non-finite confidence"};
    }
  }
  for (const auto& b : frame.balls) {
    if (auto p = detail::checkPoint("VISION ball", b.x, b.y)) return p;
    if (!std::isfinite(b.z) || !std::isfinite(b.confidence)) {
      return FrameProblem{"not_finite", "VISION ball height or confidence is not finite"};
    }
  }
  return std::nullopt;
}

// NAV_TELEMETRY as the coach takes it: a known team and robot id and a finite goal on a
// field; anything else would reach its task bookkeeping (the coach reports the kind as is).
inline std::optional<FrameProblem> checkTelemetry(const nbmsg::nav_telemetry_t& msg) {
  if (msg.team != nbmsg::team_t::BLUE && msg.team != nbmsg::team_t::YELLOW) {
    return FrameProblem{"unknown_team", "NAV_TELEMETRY team " + std::to_string(msg.team)};
  }
  if (msg.robot_id < 0 || msg.robot_id > kMaxRobotId) {
    return FrameProblem{"unknown_robot", "NAV_TELEMETRY robot id " + std::to_string(msg.robot_id)};
  }
  if (!std::isfinite(msg.goal_x) || !std::isfinite(msg.goal_y) ||
      std::abs(msg.goal_x) > kMaxAbsPosition_m || std::abs(msg.goal_y) > kMaxAbsPosition_m) {
    return FrameProblem{"bad_goal", "NAV_TELEMETRY robot " + std::to_string(msg.robot_id) +
                                        " goal (" + std::to_string(msg.goal_x) + ", " +
                                        std::to_string(msg.goal_y) + ") m"};
  }
  return std::nullopt;
}

// A NAV_TELEMETRY batch is taken whole or not at all, like a frame: a known team, and every
// robot checked as above and of the batch's team and time.
inline std::optional<FrameProblem> checkTelemetry(const nbmsg::nav_telemetry_batch_t& batch) {
  if (batch.team != nbmsg::team_t::BLUE && batch.team != nbmsg::team_t::YELLOW) {
    return FrameProblem{"unknown_team", "NAV_TELEMETRY batch team " + std::to_string(batch.team)};
  }
  for (const auto& robot : batch.robots) {
    if (auto problem = checkTelemetry(robot)) return problem;
    if (robot.team != batch.team || robot.utime != batch.utime) {
      return FrameProblem{"inconsistent_batch",
                          "NAV_TELEMETRY batch of team " + std::to_string(batch.team) + " at " +
                              std::to_string(batch.utime) + " us holds robot " +
                              std::to_string(robot.robot_id) + " of team " +
                              std::to_string(robot.team) + " at " + std::to_string(robot.utime) +
                              " us"};
    }
  }
  return std::nullopt;
}

}  // namespace navbench::node
