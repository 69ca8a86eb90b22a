#include "navbench/planner/strategies/tbb_candidates.hpp"

#include <algorithm>
#include <cmath>

#include "navbench/planner/free_space.hpp"
#include "navbench/planner/visibility_graph.hpp"

namespace navbench::planner {
namespace {

// A moved goal or escape point keeps this much clearance, so that it is free by a margin the
// sampled check cannot miss, m.
constexpr double kFreeMargin_m = 0.02;
// A remembered pivot this close is reached and dropped, m.
constexpr double kPivotReached_m = 0.05;
// Below this speed a remembered pivot has no direction to be passed along, m/s.
constexpr double kPivotMoving_mps = 0.1;

Vec2 capSpeed(const Vec2& v, double vmax) {
  const double n = v.norm();
  return n > vmax ? Vec2(v * (vmax / n)) : v;
}

}  // namespace

Vec2 unitOr(const Vec2& v, const Vec2& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Vec2(v / n) : fallback;
}

CandidateFrame::CandidateFrame(const State2D& start_in, const State2D& goal_in, double vmax)
    : start(start_in), goal(goal_in), vmax_mps(vmax) {
  to_goal = goal.position_m - start.position_m;
  distance_m = to_goal.norm();
  dir = unitOr(to_goal, Vec2::UnitX());
  normal = Vec2(-dir.y(), dir.x());
}

std::vector<Pivots> escapePivots(const CandidateFrame& frame, const ObstacleSet& obstacles,
                                 double search_radius_m) {
  NearestFreeSearch search;
  search.rings.max_radius_m = search_radius_m;
  const auto exit =
      nearestFree(FreeSpace(obstacles, 0.0, kFreeMargin_m), frame.start.position_m, search);
  if (!exit) return {};
  return {{{*exit, Vec2::Zero()}},
          {{*exit, unitOr(frame.goal.position_m - *exit, frame.dir) * (0.5 * frame.vmax_mps)}}};
}

Pivots remainingPivots(Pivots via, const Vec2& start_m) {
  while (!via.empty()) {
    const State2D& pivot = via.front();
    const Vec2 ahead = pivot.position_m - start_m;
    const bool passed =
        ahead.norm() < kPivotReached_m ||
        (pivot.velocity_mps.norm() > kPivotMoving_mps && ahead.dot(pivot.velocity_mps) < 0.0);
    if (!passed) break;
    via.erase(via.begin());
  }
  return via;
}

std::vector<Pivots> previousVariants(const Pivots& via, const TbbSamplerParams& p, double vmax_mps,
                                     std::mt19937_64& rng) {
  std::vector<Pivots> out{via};
  if (via.size() > 1) out.emplace_back(via.begin() + 1, via.end());
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < p.perturbations; ++k) {
    Pivots q = via;
    q.front().position_m += p.perturb_position_sigma_m * Vec2(gauss(rng), gauss(rng));
    q.front().velocity_mps = capSpeed(
        q.front().velocity_mps + p.perturb_velocity_sigma_mps * Vec2(gauss(rng), gauss(rng)),
        vmax_mps);
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<Pivots> evasionPivots(const Vec2& hit_m, const CandidateFrame& frame, int count,
                                  std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  std::vector<Pivots> out;
  for (int k = 0; k < count; ++k) {
    const double side = (k % 2 == 0) ? 1.0 : -1.0;
    // the k-th pair of pivots (one each side) shares an offset: integer division on purpose
    const double offset_m =
        0.25 * static_cast<double>(k / 2 + 1);  // NOLINT(bugprone-integer-division)
    const double speed = (0.3 + 0.7 * unit01(rng)) * frame.vmax_mps;
    out.push_back({{hit_m + side * offset_m * frame.normal, frame.dir * speed}});
  }
  return out;
}

std::vector<Pivots> graphPivots(const CandidateFrame& frame, const ObstacleSet& obstacles) {
  // The visibility graph knows a way around the polygons as they are now; its corners,
  // passed at rest, give straight segments that stay out of every static obstacle.
  const WaypointPath graph = planVisibilityPath(frame.start.position_m, frame.goal.position_m,
                                                obstaclePolygons(obstacles, 0.0));
  if (graph.status != PathStatus::kFound || graph.waypoints_m.size() <= 2) return {};
  const auto& w = graph.waypoints_m;
  Pivots corners;
  std::vector<Vec2> tangents;
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {
    corners.push_back({w[i], Vec2::Zero()});
    const Vec2 in = unitOr(w[i] - w[i - 1], frame.dir);
    const Vec2 out = unitOr(w[i + 1] - w[i], frame.dir);
    tangents.push_back(unitOr(in + out, out));
  }
  std::vector<Pivots> out{corners};
  for (const double f : {0.3, 0.6}) {
    Pivots moving = corners;
    for (std::size_t i = 0; i < moving.size(); ++i) {
      moving[i].velocity_mps = tangents[i] * (f * frame.vmax_mps);
    }
    out.push_back(moving);
  }
  for (const double f : {0.3, 0.6, 1.0}) {
    out.push_back({{corners.front().position_m, tangents.front() * (f * frame.vmax_mps)}});
  }
  return out;
}

std::vector<Pivots> randomPivots(const CandidateFrame& frame, const TbbSamplerParams& p,
                                 std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  const double lateral_m = std::max(0.3, p.random_lateral_fraction * frame.distance_m);
  std::vector<Pivots> out;
  for (int k = 0; k < p.random_samples; ++k) {
    const double along = 0.1 + 0.8 * unit01(rng);
    const double beside = (2.0 * unit01(rng) - 1.0) * lateral_m;
    const Vec2 pivot = frame.start.position_m + along * frame.to_goal + beside * frame.normal;
    const Vec2 heading = unitOr(frame.goal.position_m - pivot, frame.dir);
    const double turn = (2.0 * unit01(rng) - 1.0) * 0.6;
    const Vec2 v_dir(std::cos(turn) * heading.x() - std::sin(turn) * heading.y(),
                     std::sin(turn) * heading.x() + std::cos(turn) * heading.y());
    out.push_back({{pivot, v_dir * (unit01(rng) * frame.vmax_mps)}});
  }
  return out;
}

}  // namespace navbench::planner
