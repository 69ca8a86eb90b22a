#pragma once
// Plain value types shared by the simulator, planner and referee libraries.
// Nothing here knows about LCM; the nodes convert at the boundary.

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace navbench {

using Vec2 = Eigen::Vector2d;

enum class Team : std::int8_t { kBlue = 0, kYellow = 1 };

inline const char* teamName(Team team) { return team == Team::kBlue ? "blue" : "yellow"; }

// Parses "blue" / "yellow"; throws std::invalid_argument naming the bad value.
Team parseTeam(const std::string& name);

struct RobotKey {
  Team team = Team::kBlue;
  int id = 0;
  friend bool operator==(const RobotKey& a, const RobotKey& b) {
    return a.team == b.team && a.id == b.id;
  }
  friend bool operator<(const RobotKey& a, const RobotKey& b) {
    return a.team != b.team ? a.team < b.team : a.id < b.id;
  }
};

// Sim time is carried as integer microseconds on the bus; libraries use seconds.
inline std::int64_t secondsToUtime(double seconds) {
  return static_cast<std::int64_t>(seconds * 1e6 + (seconds >= 0 ? 0.5 : -0.5));
}
inline double utimeToSeconds(std::int64_t utime) { return static_cast<double>(utime) * 1e-6; }

// Wraps an angle to (-pi, pi].
double wrapAngle(double angle_rad);

}  // namespace navbench
