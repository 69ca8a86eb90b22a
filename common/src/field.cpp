#include "navbench/common/field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace navbench {

FieldGeometry FieldGeometry::divisionB() { return FieldGeometry{}; }

FieldGeometry FieldGeometry::divisionA() {
  FieldGeometry field;
  field.division = "A";
  field.length_m = 12.0;
  field.width_m = 9.0;
  field.defense_width_m = 3.6;
  field.defense_depth_m = 1.8;
  field.goal_width_m = 1.8;
  return field;
}

FieldGeometry FieldGeometry::byDivision(const std::string& division) {
  if (division == "B" || division == "b") return divisionB();
  if (division == "A" || division == "a") return divisionA();
  throw std::invalid_argument("unknown field division '" + division + "' (expected A or B)");
}

Vec2 FieldGeometry::ownGoalCenter(Team team) const {
  return Vec2(team == Team::kBlue ? -halfLength() : halfLength(), 0.0);
}

double FieldGeometry::defenseAreaSignedDistance(Team team, const Vec2& point) const {
  // Mirror so that the area always sits at negative x, touching the goal line x = -L/2.
  const double x = team == Team::kBlue ? point.x() : -point.x();
  const double y = point.y();
  const double inner_x = -halfLength() + defense_depth_m;  // field-side line
  const double half_w = defense_width_m / 2.0;
  // Distances to the three field-side edges, positive on the inner side of each.
  const double to_front = inner_x - x;
  const double to_side = half_w - std::abs(y);
  if (to_front >= 0.0 && to_side >= 0.0) {
    return std::min(to_front, to_side);  // inside: distance to the nearest boundary
  }
  // Outside: Euclidean distance to the rectangle, counted negative. Points behind the
  // goal line (x < -L/2) are measured against the extended area, since the goal line
  // is not a boundary the robot can cross into the area through.
  const double dx = std::max(0.0, -to_front);
  const double dy = std::max(0.0, -to_side);
  return -std::hypot(dx, dy);
}

bool FieldGeometry::insideField(const Vec2& point, double margin_m) const {
  return std::abs(point.x()) <= halfLength() + margin_m &&
         std::abs(point.y()) <= halfWidth() + margin_m;
}

}  // namespace navbench
