#pragma once
// The values of the scenario format that are no plain number or word, as parameter codecs
// (common/params.hpp): positions, poses, robot references and the lists of them. Each
// parse throws std::invalid_argument saying what was expected; the reader adds the file,
// line and key.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "navbench/common/params.hpp"
#include "navbench/common/types.hpp"

namespace navbench::coach {

struct Pose {
  Vec2 position_m = Vec2::Zero();
  double theta_rad = 0.0;
};

/// [x, y], m.
const params::Codec<Vec2>& positionCodec();
/// [x, y] or [x, y, theta], m and rad; theta defaults to 0.
const params::Codec<Pose>& poseCodec();
/// "blue 3".
const params::Codec<RobotKey>& robotCodec();
/// [blue 0, blue 1].
const params::Codec<std::vector<RobotKey>>& robotListCodec();
/// Exactly two robots: [blue 1, yellow 2].
const params::Codec<std::pair<RobotKey, RobotKey>>& robotPairCodec();
/// A list of lists of positions: [[[x, y], [x, y]], [[x, y], [x, y]]].
const params::Codec<std::vector<std::vector<Vec2>>>& pointListsCodec();
/// A time > 0 in s, or null (absent) for "the default".
const params::Codec<std::optional<double>>& optionalSecondsCodec();
/// true, false, or null (absent) for "the default".
const params::Codec<std::optional<bool>>& optionalFlagCodec();
/// A realism preset name: none or realistic.
const params::Codec<std::string>& realismCodec();

/// "blue 3" -> RobotKey; throws std::invalid_argument.
RobotKey parseRobotRef(const std::string& text);
std::string robotRefName(const RobotKey& robot);

}  // namespace navbench::coach
