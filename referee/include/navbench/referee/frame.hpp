#pragma once
// The referee's input frame, its validation, and the facts shared by all rules.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/common/types.hpp"
#include "navbench/referee/game_event.hpp"
#include "navbench/referee/game_state.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

struct RobotObservation {
  RobotKey key;
  // field frame, m
  Vec2 position_m = Vec2::Zero();
  // field frame, m/s
  Vec2 velocity_mps = Vec2::Zero();
};

// One judged frame, from SIM_TRUTH or from filtered VISION. The game state is not part of
// the frame: the Referee owns it (commands arrive separately) and hands it to the facts.
struct RefereeFrame {
  // sim time, s
  double time_s = 0.0;
  std::vector<RobotObservation> robots;
  // field frame, m; none when the ball is not seen
  std::optional<Vec2> ball_position_m;
};

// Why an observation (or a whole frame) was not judged. Bad input is a value, never UB.
enum class RejectReason : std::int8_t {
  kNonFiniteTime = 0,      // whole frame (or command) dropped
  kTimeWentBackwards = 1,  // whole frame dropped
  kNonFinitePosition = 2,
  kNonFiniteVelocity = 3,
  kNegativeRobotId = 4,
  kDuplicateRobot = 5,  // the first observation of a key is kept
  kNonFiniteBall = 6,   // the ball is treated as unseen
};
inline constexpr std::size_t kRejectReasonCount = 7;
const char* rejectReasonName(RejectReason reason);

struct Rejection {
  RejectReason reason = RejectReason::kNonFinitePosition;
  // the offending robot, when the rejection is about one
  std::optional<RobotKey> robot;
};

// A copy of `frame` without the observations that cannot be judged, and why each went.
// Does not look at time_s (the Referee checks time against its own clock).
struct SanitizedFrame {
  RefereeFrame frame;
  std::vector<Rejection> rejections;
};
SanitizedFrame sanitize(const RefereeFrame& frame);

struct RobotFacts {
  RobotKey key;
  Vec2 position_m = Vec2::Zero();
  Vec2 velocity_mps = Vec2::Zero();
  double speed_mps = 0.0;
  // The robot's velocity in the previous judged frame (its current velocity when it was
  // not in that frame), field frame, m/s. A contact changes the velocities within the
  // frame it happens in, so crash rules need the speed the robots approached with.
  Vec2 approach_velocity_mps = Vec2::Zero();
  // e of the robot centre against each defense area, indexed by the team defending it;
  // positive inside (FieldGeometry::defenseAreaSignedDistance), m
  std::array<double, 2> area_e_m{};

  double areaE(Team area_owner) const { return area_e_m[static_cast<std::size_t>(area_owner)]; }
  double ownAreaE() const { return areaE(key.team); }
  double opponentAreaE() const {
    return areaE(key.team == Team::kBlue ? Team::kYellow : Team::kBlue);
  }
};

// Two robots whose centres are within the contact distance.
struct Contact {
  // indices into FrameFacts::robots, a < b
  std::size_t a = 0;
  std::size_t b = 0;
  // centre distance, m
  double distance_m = 0.0;
};

struct FrameFacts {
  // sim time of the frame, s
  double time_s = 0.0;
  GamePhase phase = GamePhase::kRunning;
  // sim time the phase was entered, s
  double phase_since_s = 0.0;
  // from the field geometry, m
  double robot_radius_m = kRobotRadius_m;
  // sorted by RobotKey
  std::vector<RobotFacts> robots;
  // sorted by (a, b)
  std::vector<Contact> contacts;
  std::optional<Vec2> ball_position_m;

  double timeInPhase_s() const { return time_s - phase_since_s; }
};

// Computes the shared facts once per frame. `frame` must be sanitized (finite values,
// unique keys); the phase is taken from `game`. approach_velocity_mps is set to the
// current velocity; the Referee replaces it with the previous frame's.
FrameFacts computeFacts(const RefereeFrame& frame, const GameControllerState& game,
                        const FieldGeometry& field, double contact_distance_m = kContactDistance_m);

// The event of a robot against a defense area: the robot is the violator, and the
// depth and "entirely inside" follow from its e (reference.md "Defense area").
GameEvent areaEvent(GameEventType type, const RobotFacts& robot, double e_m,
                    const FrameFacts& facts);

}  // namespace navbench::referee
