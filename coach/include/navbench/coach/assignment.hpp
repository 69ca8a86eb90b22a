#pragma once
// Minimum-cost assignment (Hungarian algorithm, O(n^2 m)) for the marking scenario:
// defenders to marking points so that the total movement is smallest.

#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/common/types.hpp"

namespace navbench::coach {

// cost[r][c] for r < rows, c < cols, rows <= cols, every entry finite. Returns, per row,
// the column assigned to it (distinct columns) minimising the sum of the chosen costs.
// Throws std::invalid_argument for rows > cols, ragged or non-finite input.
std::vector<int> minCostAssignment(const std::vector<std::vector<double>>& cost);

// The marking point of an attacker: on the segment from the attacker to the centre of the
// goal of `defending`, `mark_distance_m` from the attacker (the goal itself when closer),
// then pulled back toward the attacker until a robot there stays `clearance_m` outside the
// defense area of `defending`.
Vec2 markingPoint(const FieldGeometry& field, Team defending, const Vec2& attacker_m,
                  double mark_distance_m, double clearance_m);

// Defender i -> index of the point it takes; points.size() >= defenders.size(). Minimises
// the total straight-line distance.
std::vector<int> assignDefenders(const std::vector<Vec2>& defenders_m,
                                 const std::vector<Vec2>& points_m);

}  // namespace navbench::coach
