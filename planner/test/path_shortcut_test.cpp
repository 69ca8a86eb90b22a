#include "navbench/planner/path_shortcut.hpp"

#include <gtest/gtest.h>

#include <random>

#include "navbench/planner/polygon_union.hpp"

namespace navbench::planner {
namespace {

// Free space outside a few discs, exactly; work = segments checked.
class Discs final : public SegmentCheck {
 public:
  explicit Discs(std::vector<std::pair<Vec2, double>> discs) : discs_(std::move(discs)) {}
  bool segmentFree(const Vec2& a, const Vec2& b) const override {
    ++work_;
    for (const auto& [c, r] : discs_) {
      if (pointSegmentDistance(c, a, b) < r) return false;
    }
    return true;
  }
  long work() const override { return work_; }

 private:
  std::vector<std::pair<Vec2, double>> discs_;
  mutable long work_ = 0;
};

TEST(PullString, KeepsOnlyTheCornersTheObstaclesNeed) {
  const Discs none({});
  const std::vector<Vec2> zigzag{Vec2(0, 0), Vec2(1, 1), Vec2(2, -1), Vec2(3, 1), Vec2(4, 0)};
  EXPECT_EQ(pullString(zigzag, none), (std::vector<Vec2>{Vec2(0, 0), Vec2(4, 0)}));
  // A disc on the line from start to goal: some corner must stay, and every kept leg is free.
  const Discs one({{Vec2(2, 0), 0.5}});
  const auto pulled = pullString(zigzag, one);
  ASSERT_GE(pulled.size(), 3u);
  EXPECT_EQ(pulled.front(), Vec2(0, 0));
  EXPECT_EQ(pulled.back(), Vec2(4, 0));
  for (std::size_t i = 1; i < pulled.size(); ++i) {
    EXPECT_TRUE(one.segmentFree(pulled[i - 1], pulled[i]));
  }
}

TEST(Densify, PointsAtMostTheSpacingApartOnTheSamePolyline) {
  const auto dense = densify({Vec2(0, 0), Vec2(1, 0), Vec2(1, 0.25)}, 0.3);
  // 1 m in 4 pieces of 0.25, 0.25 m in one.
  ASSERT_EQ(dense.size(), 1u + 4u + 1u);
  EXPECT_TRUE(dense[2].isApprox(Vec2(0.5, 0)));
  EXPECT_EQ(dense[4], Vec2(1, 0));
  EXPECT_EQ(dense.back(), Vec2(1, 0.25));
}

TEST(TightenCorners, PullsACornerOntoTheObstacle) {
  // Around a disc of radius 0.5 at (2, 0) through a wide corner at (2, 2): the corner slides
  // toward the chord until a leg would touch the disc, at most 2^-8 short of it.
  const Discs one({{Vec2(2, 0), 0.5}});
  const auto tight = tightenCorners({Vec2(0, 0), Vec2(2, 2), Vec2(4, 0)}, one);
  ASSERT_EQ(tight.size(), 3u);
  EXPECT_LT(tight[1].y(), 2.0);
  EXPECT_GT(tight[1].y(), 0.5);
  EXPECT_TRUE(one.segmentFree(tight[0], tight[1]));
  EXPECT_TRUE(one.segmentFree(tight[1], tight[2]));
  // The leg passes the disc within the bisection's resolution of its edge.
  EXPECT_LT(pointSegmentDistance(Vec2(2, 0), tight[0], tight[1]), 0.5 + 0.02);
}

TEST(TightenCorners, StopsWhenTheWorkBudgetIsSpent) {
  const Discs one({{Vec2(2, 0), 0.5}});
  CornerTightening none;
  none.work_budget = 0;
  const std::vector<Vec2> path{Vec2(0, 0), Vec2(2, 2), Vec2(4, 0)};
  EXPECT_EQ(tightenCorners(path, one, none), path);
  EXPECT_EQ(one.work(), 0);
}

TEST(ShortcutPath, SeededPathsStayFreeAndNeverGetLonger) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  const Discs discs({{Vec2(0, 0), 0.4}, {Vec2(1, 1), 0.3}});
  int checked = 0;
  for (int i = 0; i < 300 && checked < 60; ++i) {
    // A random free polyline of 4 points.
    std::vector<Vec2> path{Vec2(-3, pos(rng))};
    for (int k = 0; k < 3; ++k) path.emplace_back(pos(rng), pos(rng));
    path.emplace_back(3, pos(rng));
    bool free = true;
    for (std::size_t k = 1; k < path.size(); ++k) {
      free = free && discs.segmentFree(path[k - 1], path[k]);
    }
    if (!free) continue;
    ++checked;
    const auto shorter = shortcutPath(path, discs);
    double before = 0.0, after = 0.0;
    for (std::size_t k = 1; k < path.size(); ++k) before += (path[k] - path[k - 1]).norm();
    for (std::size_t k = 1; k < shorter.size(); ++k) {
      after += (shorter[k] - shorter[k - 1]).norm();
      ASSERT_TRUE(discs.segmentFree(shorter[k - 1], shorter[k])) << i;
    }
    // The ends stay (densify recomputes the last point, to within rounding).
    ASSERT_EQ(shorter.front(), path.front());
    ASSERT_TRUE(shorter.back().isApprox(path.back(), 1e-12));
    ASSERT_LE(after, before + 1e-9) << i;
  }
  EXPECT_GE(checked, 20);
}

}  // namespace
}  // namespace navbench::planner
