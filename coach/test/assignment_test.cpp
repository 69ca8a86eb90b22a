#include "navbench/coach/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace navbench::coach {
namespace {

double totalCost(const std::vector<std::vector<double>>& cost, const std::vector<int>& pick) {
  double sum = 0.0;
  for (std::size_t r = 0; r < pick.size(); ++r) sum += cost[r][static_cast<std::size_t>(pick[r])];
  return sum;
}

// Tries every injective row -> column map.
double bruteForce(const std::vector<std::vector<double>>& cost) {
  const std::size_t rows = cost.size();
  const std::size_t cols = cost[0].size();
  std::vector<int> columns(cols);
  std::iota(columns.begin(), columns.end(), 0);
  double best = 1e300;
  do {
    double sum = 0.0;
    for (std::size_t r = 0; r < rows; ++r) sum += cost[r][static_cast<std::size_t>(columns[r])];
    best = std::min(best, sum);
  } while (std::next_permutation(columns.begin(), columns.end()));
  return best;
}

TEST(Assignment, HandComputedThreeByThree) {
  // Greedy (row 0 takes its cheapest, column 0) would give 1 + 5 + 3 = 9 or worse;
  // the optimum is 2 + 1 + 2 = 5 with rows -> columns (1, 0, 2).
  const std::vector<std::vector<double>> cost = {{1, 2, 9}, {1, 5, 7}, {8, 9, 2}};
  const std::vector<int> pick = minCostAssignment(cost);
  EXPECT_EQ(pick, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(totalCost(cost, pick), 5.0);
}

TEST(Assignment, EqualsBruteForceOnRandomCases) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> value(0.0, 10.0);
  std::uniform_int_distribution<int> size(1, 6);
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t rows = static_cast<std::size_t>(size(rng));
    const std::size_t cols = rows + static_cast<std::size_t>(size(rng) % 3);
    std::vector<std::vector<double>> cost(rows, std::vector<double>(cols));
    for (auto& row : cost) {
      for (auto& c : row) c = trial % 4 == 0 ? std::round(value(rng)) : value(rng);  // ties too
    }
    const std::vector<int> pick = minCostAssignment(cost);
    ASSERT_EQ(pick.size(), rows);
    std::vector<int> sorted = pick;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "trial " << trial;
    EXPECT_GE(sorted.front(), 0);
    EXPECT_LT(sorted.back(), static_cast<int>(cols));
    EXPECT_NEAR(totalCost(cost, pick), bruteForce(cost), 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, MisuseThrows) {
  EXPECT_THROW(minCostAssignment({{1.0}, {2.0}}), std::invalid_argument);
  EXPECT_THROW(minCostAssignment({{1.0, 2.0}, {2.0}}), std::invalid_argument);
  EXPECT_THROW(minCostAssignment({{std::nan("")}}), std::invalid_argument);
  EXPECT_TRUE(minCostAssignment({}).empty());
}

TEST(Assignment, DefendersTakeTheCloserPoints) {
  const std::vector<Vec2> defenders = {Vec2(0, 0), Vec2(0, 2)};
  const std::vector<Vec2> points = {Vec2(0.1, 2.0), Vec2(5, 5), Vec2(0.1, 0.0)};
  EXPECT_EQ(assignDefenders(defenders, points), (std::vector<int>{2, 0}));
}

TEST(MarkingPoint, OnTheLineToTheGoalAtTheDistance) {
  const FieldGeometry field;  // division B, blue goal at (-4.5, 0)
  // attacker at (-2.5, 0): the line runs along x; 0.3 m toward the goal is (-2.8, 0)
  const Vec2 p = markingPoint(field, Team::kBlue, Vec2(-2.5, 0.0), 0.3, 0.11);
  EXPECT_NEAR(p.x(), -2.8, 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  // attacker at (-3.3, 0): 0.3 m would be at -3.6 (0.1 m from the area at -3.5 is not
  // enough: -3.6 is inside). Walked back in 1 cm steps to keep 0.11 m clearance:
  // the point must be at x >= -3.39 and still on the line.
  const Vec2 q = markingPoint(field, Team::kBlue, Vec2(-3.3, 0.0), 0.3, 0.11);
  EXPECT_NEAR(q.y(), 0.0, 1e-12);
  EXPECT_LE(field.defenseAreaSignedDistance(Team::kBlue, q), -0.11);
  EXPECT_GE(q.x(), -3.39 - 1e-9);
  EXPECT_LE(q.x(), -3.38 + 1e-9);
}

}  // namespace
}  // namespace navbench::coach
