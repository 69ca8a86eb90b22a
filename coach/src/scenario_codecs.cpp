#include "navbench/coach/scenario_codecs.hpp"

#include <sstream>
#include <stdexcept>

namespace navbench::coach {

namespace {

using params::Node;
using params::detail::formatNumber;
using params::detail::parseNumber;

std::string formatPosition(const Vec2& p) {
  return "[" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + "]";
}

// The i-th of a list's numbers; says which one is wrong.
double numberAt(const Node& list, std::size_t i) {
  try {
    return parseNumber(list.items[i]);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("[" + std::to_string(i) + "]: " + error.what());
  }
}

Vec2 parsePosition(const Node& node) {
  if (!node.isList() || node.items.size() != 2) {
    throw std::invalid_argument("expected a position [x, y], got " + node.describe());
  }
  return Vec2(numberAt(node, 0), numberAt(node, 1));
}

const Node& listOf(const Node& node, const char* what) {
  if (!node.isList()) {
    throw std::invalid_argument(std::string("expected a list of ") + what + ", got " +
                                node.describe());
  }
  return node;
}

RobotKey parseRobotNode(const Node& node) {
  if (!node.isScalar()) {
    throw std::invalid_argument("expected a robot like 'blue 3', got " + node.describe());
  }
  return parseRobotRef(node.scalar);
}

}  // namespace

RobotKey parseRobotRef(const std::string& text) {
  std::istringstream in(text);
  std::string team;
  int id = -1;
  std::string rest;
  if (!(in >> team >> id) || (in >> rest) || id < 0) {
    throw std::invalid_argument("'" + text + "' is not a robot reference like 'blue 3'");
  }
  return RobotKey{parseTeam(team), id};
}

std::string robotRefName(const RobotKey& robot) {
  return std::string(teamName(robot.team)) + " " + std::to_string(robot.id);
}

const params::Codec<Vec2>& positionCodec() {
  static const params::Codec<Vec2> codec{parsePosition, formatPosition};
  return codec;
}

const params::Codec<Pose>& poseCodec() {
  static const params::Codec<Pose> codec{
      [](const Node& node) {
        if (!node.isList() || node.items.size() < 2 || node.items.size() > 3) {
          throw std::invalid_argument("expected a position [x, y] or [x, y, theta], got " +
                                      node.describe());
        }
        Pose pose;
        pose.position_m = Vec2(numberAt(node, 0), numberAt(node, 1));
        if (node.items.size() == 3) pose.theta_rad = numberAt(node, 2);
        return pose;
      },
      [](const Pose& pose) {
        return "[" + formatNumber(pose.position_m.x()) + ", " + formatNumber(pose.position_m.y()) +
               ", " + formatNumber(pose.theta_rad) + "]";
      }};
  return codec;
}

const params::Codec<RobotKey>& robotCodec() {
  static const params::Codec<RobotKey> codec{parseRobotNode, robotRefName};
  return codec;
}

const params::Codec<std::vector<RobotKey>>& robotListCodec() {
  static const params::Codec<std::vector<RobotKey>> codec{
      [](const Node& node) {
        std::vector<RobotKey> robots;
        for (const Node& item : listOf(node, "robots").items) {
          robots.push_back(parseRobotNode(item));
        }
        return robots;
      },
      [](const std::vector<RobotKey>& robots) {
        std::string text = "[";
        for (const auto& robot : robots) {
          text += (text.size() > 1 ? ", " : "") + robotRefName(robot);
        }
        return text + "]";
      }};
  return codec;
}

const params::Codec<std::pair<RobotKey, RobotKey>>& robotPairCodec() {
  static const params::Codec<std::pair<RobotKey, RobotKey>> codec{
      [](const Node& node) {
        if (!node.isList() || node.items.size() != 2) {
          throw std::invalid_argument("expected two robots, like [blue 1, yellow 2], got " +
                                      node.describe());
        }
        return std::make_pair(parseRobotNode(node.items[0]), parseRobotNode(node.items[1]));
      },
      [](const std::pair<RobotKey, RobotKey>& pair) {
        return "[" + robotRefName(pair.first) + ", " + robotRefName(pair.second) + "]";
      }};
  return codec;
}

const params::Codec<std::vector<std::vector<Vec2>>>& pointListsCodec() {
  static const params::Codec<std::vector<std::vector<Vec2>>> codec{
      [](const Node& node) {
        std::vector<std::vector<Vec2>> lists;
        for (const Node& list : listOf(node, "lists of positions").items) {
          lists.emplace_back();
          for (const Node& item : listOf(list, "positions").items) {
            lists.back().push_back(parsePosition(item));
          }
        }
        return lists;
      },
      [](const std::vector<std::vector<Vec2>>& lists) {
        std::string text = "[";
        for (std::size_t i = 0; i < lists.size(); ++i) {
          text += i > 0 ? ", [" : "[";
          for (std::size_t j = 0; j < lists[i].size(); ++j) {
            text += (j > 0 ? ", " : "") + formatPosition(lists[i][j]);
          }
          text += "]";
        }
        return text + "]";
      }};
  return codec;
}

const params::Codec<std::optional<double>>& optionalSecondsCodec() {
  static const params::Codec<std::optional<double>> codec{
      [](const Node& node) -> std::optional<double> {
        if (node.isNull()) return std::nullopt;
        const double value = parseNumber(node);
        if (!(value > 0.0)) throw std::invalid_argument("must be > 0 s, got " + node.scalar);
        return value;
      },
      [](const std::optional<double>& value) {
        return value ? formatNumber(*value) : std::string("null");
      }};
  return codec;
}

const params::Codec<std::optional<bool>>& optionalFlagCodec() {
  static const params::Codec<std::optional<bool>> codec{
      [](const Node& node) -> std::optional<bool> {
        if (node.isNull()) return std::nullopt;
        return params::detail::parseFlag(node);
      },
      [](const std::optional<bool>& value) {
        return value ? std::string(*value ? "true" : "false") : std::string("null");
      }};
  return codec;
}

const params::Codec<std::string>& realismCodec() {
  static const params::Codec<std::string> codec{
      [](const Node& node) {
        std::string name = params::detail::parseText(node);
        if (name != "none" && name != "realistic") {
          throw std::invalid_argument("unknown preset '" + name + "' (expected none or realistic)");
        }
        return name;
      },
      [](const std::string& name) { return params::detail::formatText(name); }};
  return codec;
}

}  // namespace navbench::coach
