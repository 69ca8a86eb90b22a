#include "navbench/referee/frame.hpp"

#include <algorithm>
#include <set>

namespace navbench::referee {

const char* rejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNonFiniteTime:
      return "non-finite time";
    case RejectReason::kTimeWentBackwards:
      return "time went backwards";
    case RejectReason::kNonFinitePosition:
      return "non-finite position";
    case RejectReason::kNonFiniteVelocity:
      return "non-finite velocity";
    case RejectReason::kNegativeRobotId:
      return "negative robot id";
    case RejectReason::kDuplicateRobot:
      return "duplicate robot";
    case RejectReason::kNonFiniteBall:
      return "non-finite ball position";
  }
  return "unknown";
}

SanitizedFrame sanitize(const RefereeFrame& frame) {
  SanitizedFrame out;
  out.frame.time_s = frame.time_s;
  out.frame.robots.reserve(frame.robots.size());
  std::set<RobotKey> seen;
  for (const RobotObservation& robot : frame.robots) {
    std::optional<RejectReason> reason;
    if (robot.key.id < 0) {
      reason = RejectReason::kNegativeRobotId;
    } else if (!robot.position_m.allFinite()) {
      reason = RejectReason::kNonFinitePosition;
    } else if (!robot.velocity_mps.allFinite()) {
      reason = RejectReason::kNonFiniteVelocity;
    } else if (!seen.insert(robot.key).second) {
      reason = RejectReason::kDuplicateRobot;
    }
    if (reason) {
      out.rejections.push_back(Rejection{*reason, robot.key});
    } else {
      out.frame.robots.push_back(robot);
    }
  }
  if (frame.ball_position_m) {
    if (frame.ball_position_m->allFinite()) {
      out.frame.ball_position_m = frame.ball_position_m;
    } else {
      out.rejections.push_back(Rejection{RejectReason::kNonFiniteBall, std::nullopt});
    }
  }
  return out;
}

FrameFacts computeFacts(const RefereeFrame& frame, const GameControllerState& game,
                        const FieldGeometry& field, double contact_distance_m) {
  FrameFacts facts;
  facts.time_s = frame.time_s;
  facts.phase = game.phase;
  facts.phase_since_s = game.phase_since_s;
  facts.robot_radius_m = field.robot_radius_m;
  facts.ball_position_m = frame.ball_position_m;

  facts.robots.reserve(frame.robots.size());
  for (const RobotObservation& robot : frame.robots) {
    RobotFacts r;
    r.key = robot.key;
    r.position_m = robot.position_m;
    r.velocity_mps = robot.velocity_mps;
    r.speed_mps = robot.velocity_mps.norm();
    r.approach_velocity_mps = robot.velocity_mps;
    for (Team owner : {Team::kBlue, Team::kYellow}) {
      r.area_e_m[static_cast<std::size_t>(owner)] =
          field.defenseAreaSignedDistance(owner, robot.position_m);
    }
    facts.robots.push_back(r);
  }
  // Sorted keys make every rule's output independent of the order robots arrive in.
  std::sort(facts.robots.begin(), facts.robots.end(),
            [](const RobotFacts& a, const RobotFacts& b) { return a.key < b.key; });

  for (std::size_t a = 0; a < facts.robots.size(); ++a) {
    for (std::size_t b = a + 1; b < facts.robots.size(); ++b) {
      const double distance_m = (facts.robots[b].position_m - facts.robots[a].position_m).norm();
      if (distance_m <= contact_distance_m) facts.contacts.push_back(Contact{a, b, distance_m});
    }
  }
  return facts;
}

GameEvent areaEvent(GameEventType type, const RobotFacts& robot, double e_m,
                    const FrameFacts& facts) {
  const double radius_m = facts.robot_radius_m;
  GameEvent event;
  event.type = type;
  event.time_s = facts.time_s;
  event.by_team = robot.key.team;
  event.violator = robot.key;
  event.location = robot.position_m;
  event.invasion_depth_m = std::max(0.0, e_m + radius_m);
  event.fully_inside = e_m >= radius_m;
  event.speed_mps = robot.speed_mps;
  return event;
}

}  // namespace navbench::referee
