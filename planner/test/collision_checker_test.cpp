#include "navbench/planner/collision_checker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "navbench/planner/bang_bang_2d.hpp"

namespace navbench::planner {
namespace {

// Straight motion at constant velocity, the simplest trajectory the checker accepts.
struct Line {
  Vec2 p0;
  Vec2 v;
  double T;
  double duration() const { return T; }
  Vec2 position(double t) const { return p0 + v * std::min(t, T); }
};

struct RawWorld {
  double robot_radius;
  std::vector<std::pair<Vec2, double>> circles;        // physical centre, radius
  std::vector<std::pair<Vec2, Vec2>> boxes;            // min, max
  std::vector<std::tuple<Vec2, Vec2, double>> movers;  // centre, velocity, radius
  double horizon;
};

// Written without the library's obstacle types, as an independent oracle.
double bruteDistance(const RawWorld& w, const Vec2& p, double t) {
  double best = INFINITY;
  for (const auto& [c, r] : w.circles) best = std::min(best, (p - c).norm() - r - w.robot_radius);
  for (const auto& [lo, hi] : w.boxes) {
    const double cx = std::clamp(p.x(), lo.x(), hi.x());
    const double cy = std::clamp(p.y(), lo.y(), hi.y());
    double d = std::hypot(p.x() - cx, p.y() - cy);
    if (d == 0.0) {
      d = -std::min({p.x() - lo.x(), hi.x() - p.x(), p.y() - lo.y(), hi.y() - p.y()});
    }
    best = std::min(best, d - w.robot_radius);
  }
  for (const auto& [c, v, r] : w.movers) {
    const Vec2 at = c + v * std::min(std::max(t, 0.0), w.horizon);
    best = std::min(best, (p - at).norm() - r - w.robot_radius);
  }
  return best;
}

TEST(CollisionChecker, FreeTrajectoryReportsClearance) {
  ObstacleSet set(0.1);
  set.add(StaticCircle{Vec2(1, 1), 0.2});
  const Line line{Vec2(0, 0), Vec2(1, 0), 2.0};
  const CollisionReport r = checkTrajectory(line, set, {0.01, 0.0, true});
  EXPECT_FALSE(r.collides);
  EXPECT_NEAR(r.min_clearance_m, 0.7, 1e-12);  // at (1, 0): 1 - 0.2 - 0.1
  EXPECT_NEAR(r.min_clearance_at_s, 1.0, 1e-9);
  EXPECT_EQ(r.samples_checked, 201);
}

TEST(CollisionChecker, FindsFirstCollisionWithAMovingRobot) {
  ObstacleSet set(0.09);
  // Crosses the line y = 0 at x = 1 at t = 1 s.
  set.add(MovingCircle{Vec2(1, -1), Vec2(0, 1), 0.09, 2.0});
  const Line line{Vec2(0, 0), Vec2(1, 0), 2.0};
  const CollisionReport r = checkTrajectory(line, set, {0.01, 0.0, true});
  ASSERT_TRUE(r.collides);
  // Relative position (1 - t, 1 - t): first below 0.18 m once (1 - t) sqrt(2) < 0.18.
  const double t_expected = 1.0 - 0.18 / std::sqrt(2.0);
  EXPECT_GE(r.first_collision_s, t_expected);
  EXPECT_LT(r.first_collision_s, t_expected + 0.01);
}

TEST(CollisionChecker, HoldsTheEndPoint) {
  ObstacleSet set(0.0);
  set.add(MovingCircle{Vec2(3, 0), Vec2(-1, 0), 0.1, 5.0});
  const Line line{Vec2(0, 0), Vec2(1, 0), 1.0};  // stops at (1, 0) at t = 1
  EXPECT_FALSE(checkTrajectory(line, set, {0.01, 0.0, true}).collides);
  const CollisionReport held = checkTrajectory(line, set, {0.01, 1.5, true});
  EXPECT_TRUE(held.collides);
  EXPECT_NEAR(held.first_collision_s, 1.91, 0.011);
}

TEST(CollisionChecker, ClosedFormClosestApproach) {
  // A robot and a moving obstacle both in straight lines: the relative motion is linear,
  // so the closest approach has a closed form the sampled check must approach.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> vel(-2.0, 2.0);
  for (int i = 0; i < 500; ++i) {
    const Line line{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng)), 1.5};
    const Vec2 c(pos(rng), pos(rng));
    const Vec2 v(vel(rng), vel(rng));
    ObstacleSet set(0.0);
    set.add(MovingCircle{c, v, 0.0, 10.0});
    const Vec2 rel_p = line.p0 - c;
    const Vec2 rel_v = line.v - v;
    const double t_free = rel_v.squaredNorm() > 0 ? -rel_p.dot(rel_v) / rel_v.squaredNorm() : 0.0;
    const double t_star = std::clamp(t_free, 0.0, 1.5);
    const double exact = (rel_p + rel_v * t_star).norm();
    const double dt = 0.001;
    const CollisionReport r = checkTrajectory(line, set, {dt, 0.0, false});
    // Sampling can only overestimate, by at most half a step of relative travel.
    ASSERT_GE(r.min_clearance_m, exact - 1e-12);
    ASSERT_LE(r.min_clearance_m, exact + rel_v.norm() * dt / 2 + 1e-12);
  }
}

TEST(CollisionChecker, AgreesWithBruteForceOnRandomWorlds) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::uniform_real_distribution<double> vel(-2.0, 2.0);
  std::uniform_real_distribution<double> size(0.05, 0.6);
  const MotionLimits lim{3.0, 3.0, 4.0};
  int collisions = 0;
  for (int i = 0; i < 1000; ++i) {
    RawWorld w{0.09, {}, {}, {}, 0.8};
    ObstacleSet set(w.robot_radius);
    for (int k = 0; k < 3; ++k) {
      const Vec2 c(pos(rng), pos(rng));
      const double r = size(rng);
      w.circles.emplace_back(c, r);
      set.add(StaticCircle{c, r});
      const Vec2 lo(pos(rng), pos(rng));
      const Vec2 hi = lo + Vec2(size(rng), size(rng));
      w.boxes.emplace_back(lo, hi);
      set.add(StaticRectangle{lo, hi});
      const Vec2 mc(pos(rng), pos(rng));
      const Vec2 mv(vel(rng), vel(rng));
      w.movers.emplace_back(mc, mv, 0.09);
      set.add(MovingCircle{mc, mv, 0.09, w.horizon});
    }
    const BangBang2D traj({Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))},
                          {Vec2(pos(rng), pos(rng)), Vec2::Zero()}, lim);
    const CollisionCheckParams params{0.02, 0.3, true};
    const CollisionReport r = checkTrajectory(traj, set, params);

    // Brute force: the same sample instants, the independent distance.
    bool collides = false;
    double first = INFINITY;
    double clearance = INFINITY;
    const double t_end = traj.duration() + params.hold_end_s;
    for (int k = 0;; ++k) {
      const double t = std::min(k * params.dt_s, t_end);
      const double d = bruteDistance(w, traj.position(t), t);
      clearance = std::min(clearance, d);
      if (d < 0) {
        collides = true;
        first = t;
        break;
      }
      if (t >= t_end) break;
    }
    collisions += collides ? 1 : 0;
    ASSERT_EQ(r.collides, collides) << "case " << i;
    if (collides) {
      ASSERT_NEAR(r.first_collision_s, first, 1e-12) << "case " << i;
    }
    ASSERT_NEAR(r.min_clearance_m, clearance, 1e-9) << "case " << i;
  }
  // Both outcomes must actually occur for the comparison to mean anything.
  EXPECT_GT(collisions, 100);
  EXPECT_LT(collisions, 900);
}

TEST(CollisionChecker, RejectsBadParams) {
  const ObstacleSet set(0.0);
  const Line line{Vec2::Zero(), Vec2::Zero(), 1.0};
  EXPECT_THROW(checkTrajectory(line, set, {0.0, 0.0, true}), std::invalid_argument);
  EXPECT_THROW(checkTrajectory(line, set, {0.1, -1.0, true}), std::invalid_argument);
}

}  // namespace
}  // namespace navbench::planner
