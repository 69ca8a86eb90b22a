#pragma once
// SSL field geometry (rules 2023/2024). Field frame: origin at the centre spot, x toward
// the yellow goal, y to the left, metres. Blue defends the goal at negative x.

#include <string>

#include "navbench/common/types.hpp"

namespace navbench {

struct FieldGeometry {
  std::string division = "B";
  // playing area between the touch and goal lines, m
  double length_m = 9.0;
  double width_m = 6.0;
  // defense area: extent along y (width) and into the field along x (depth), m
  double defense_width_m = 2.0;
  double defense_depth_m = 1.0;
  double goal_width_m = 1.0;
  double goal_depth_m = 0.18;
  // run-off area between the field lines and the boundary walls, m
  double boundary_width_m = 0.3;
  double center_circle_radius_m = 0.5;
  double robot_radius_m = 0.09;
  double robot_height_m = 0.15;
  double ball_radius_m = 0.0215;
  int max_robots_per_team = 11;

  static FieldGeometry divisionB();
  static FieldGeometry divisionA();
  // "A" or "B"; throws std::invalid_argument naming the bad value.
  static FieldGeometry byDivision(const std::string& division);

  double halfLength() const { return length_m / 2.0; }
  double halfWidth() const { return width_m / 2.0; }

  // Centre of the goal line of the goal that `team` defends.
  Vec2 ownGoalCenter(Team team) const;

  // Signed distance from `point` to the field-side boundary of `team`'s defense area,
  // positive inside the area (the referee's `e`, reference.md "Defense area"). The area is
  // the rectangle touching the goal line; the goal-line side is not a boundary.
  double defenseAreaSignedDistance(Team team, const Vec2& point) const;

  // True when `point` lies in the playing area extended by `margin_m` (may be negative).
  bool insideField(const Vec2& point, double margin_m = 0.0) const;
};

}  // namespace navbench
