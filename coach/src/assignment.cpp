#include "navbench/coach/assignment.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace navbench::coach {

namespace {

// Throws std::invalid_argument for rows > cols, ragged or non-finite input.
void checkCostMatrix(const std::vector<std::vector<double>>& cost) {
  const std::size_t rows = cost.size();
  const std::size_t cols = cost[0].size();
  if (rows > cols) {
    throw std::invalid_argument("minCostAssignment: " + std::to_string(rows) + " rows but only " +
                                std::to_string(cols) + " columns");
  }
  for (const auto& row : cost) {
    if (row.size() != cols) throw std::invalid_argument("minCostAssignment: ragged cost matrix");
    for (double c : row) {
      if (!std::isfinite(c)) throw std::invalid_argument("minCostAssignment: non-finite cost");
    }
  }
}

}  // namespace

std::vector<int> minCostAssignment(const std::vector<std::vector<double>>& cost) {
  const std::size_t rows = cost.size();
  if (rows == 0) return {};
  checkCostMatrix(cost);
  const std::size_t cols = cost[0].size();
  // Shortest augmenting paths with row/column potentials (Kuhn-Munkres). Index 0 is a
  // virtual column that holds the row being inserted; rows and columns are 1-based.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0.0), v(cols + 1, 0.0);
  std::vector<std::size_t> row_of_col(cols + 1, 0), way(cols + 1, 0);
  for (std::size_t i = 1; i <= rows; ++i) {
    row_of_col[0] = i;
    std::size_t col = 0;
    std::vector<double> min_reduced(cols + 1, inf);
    std::vector<bool> used(cols + 1, false);
    do {
      used[col] = true;
      const std::size_t row = row_of_col[col];
      double delta = inf;
      std::size_t next = 0;
      for (std::size_t j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double reduced = cost[row - 1][j - 1] - u[row] - v[j];
        if (reduced < min_reduced[j]) {
          min_reduced[j] = reduced;
          way[j] = col;
        }
        if (min_reduced[j] < delta) {
          delta = min_reduced[j];
          next = j;
        }
      }
      for (std::size_t j = 0; j <= cols; ++j) {
        if (used[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          min_reduced[j] -= delta;
        }
      }
      col = next;
    } while (row_of_col[col] != 0);
    do {
      const std::size_t prev = way[col];
      row_of_col[col] = row_of_col[prev];
      col = prev;
    } while (col != 0);
  }
  std::vector<int> assignment(rows, -1);
  for (std::size_t j = 1; j <= cols; ++j) {
    if (row_of_col[j] != 0) assignment[row_of_col[j] - 1] = static_cast<int>(j - 1);
  }
  return assignment;
}

Vec2 markingPoint(const FieldGeometry& field, Team defending, const Vec2& attacker_m,
                  double mark_distance_m, double clearance_m) {
  const Vec2 goal = field.ownGoalCenter(defending);
  const Vec2 to_goal = goal - attacker_m;
  const double length = to_goal.norm();
  if (length < 1e-9) return attacker_m;
  const Vec2 direction = to_goal / length;
  const double wanted = std::min(mark_distance_m, length);
  // The line runs into the defense area when the attacker is close to it: walk back
  // toward the attacker in 1 cm steps until a robot there is clear of the area.
  double along = wanted;
  for (int step = 1; along > 0.0 && field.defenseAreaSignedDistance(
                                        defending, attacker_m + along * direction) > -clearance_m;
       ++step) {
    along = wanted - 0.01 * step;
  }
  return attacker_m + std::max(0.0, along) * direction;
}

std::vector<int> assignDefenders(const std::vector<Vec2>& defenders_m,
                                 const std::vector<Vec2>& points_m) {
  std::vector<std::vector<double>> cost(defenders_m.size(),
                                        std::vector<double>(points_m.size(), 0.0));
  for (std::size_t i = 0; i < defenders_m.size(); ++i) {
    for (std::size_t j = 0; j < points_m.size(); ++j) {
      cost[i][j] = (defenders_m[i] - points_m[j]).norm();
    }
  }
  return minCostAssignment(cost);
}

}  // namespace navbench::coach
