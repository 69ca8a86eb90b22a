#pragma once
// VG: visibility graph + Dijkstra + the discrete navigator (thesis section 3.2).
//
// Each cycle the path is re-planned from the robot's filtered position over the obstacle
// polygons at t = 0 (robots where they are now). The navigator then commands a velocity
// vector toward the next waypoint whose length is scaled with the distance to that waypoint
// and clamped to [min_speed, max_speed], so the robot slows down at every waypoint switch;
// a waypoint counts as reached within switch_radius_m (PathFollower). There is no
// trajectory: the samples are the waypoint path walked at the same navigator law
// (walkWaypoints).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "navbench/common/params.hpp"
#include "navbench/planner/strategy.hpp"
#include "navbench/planner/visibility_graph.hpp"

namespace navbench::planner {

struct VgParams {
  double min_speed_mps = 0.3;
  double max_speed_mps = 3.0;
  double speed_gain_per_s = 3.0;
  double approach_decel_mps2 = 1.5;
  double switch_radius_m = 0.1;
  int circle_sides = 8;
  double vertex_margin_m = 0.01;
  double sample_dt_s = 0.05;
  double arrival_tolerance_m = 0.01;
  double max_rollout_s = 20.0;

  template <class V>
  void declare(V& v) {
    v.number("min_speed_mps", min_speed_mps, "m/s", params::atLeast(0.0),
             "speed floor toward an intermediate waypoint (and toward the goal until it is "
             "within min_speed / gain)");
    v.number("max_speed_mps", max_speed_mps, "m/s", params::above(0.0),
             "speed ceiling; the task's limit caps it further");
    v.number("speed_gain_per_s", speed_gain_per_s, "1/s", params::above(0.0),
             "commanded speed per metre to the current waypoint");
    v.number("approach_decel_mps2", approach_decel_mps2, "m/s^2", params::above(0.0),
             "the speed also stays below sqrt(2 a d), a braking curve to each waypoint");
    v.number("switch_radius_m", switch_radius_m, "m", params::atLeast(0.0),
             "an intermediate waypoint is reached within this");
    v.integer("circle_sides", circle_sides, "", params::atLeast(3),
              "robots become circumscribing N-gons");
    v.number("vertex_margin_m", vertex_margin_m, "m", params::atLeast(0.0),
             "polygons grow this much beyond the inflated obstacles");
    v.number("sample_dt_s", sample_dt_s, "s", params::above(0.0),
             "spacing of the timed path samples");
    v.number("arrival_tolerance_m", arrival_tolerance_m, "m", params::above(0.0),
             "the timed rollout ends this close to the goal");
    v.number("max_rollout_s", max_rollout_s, "s", params::above(0.0),
             "the timed rollout stops after this long");
  }
  /// min_speed_mps <= max_speed_mps.
  void validate() const;
};

/// The discrete navigator's law: the velocity command at `position_m` for the waypoint path
/// `waypoints_m` (start first), skipping intermediate waypoints within the switch radius.
/// `next_index` returns the index of the waypoint aimed at. Pure; for tests and the rollout.
Vec2 discreteNavigatorCommand(const std::vector<Vec2>& waypoints_m, const Vec2& position_m,
                              const VgParams& params, double vmax_mps, std::size_t& next_index);

class VgStrategy final : public NavigationStrategy {
 public:
  /// Throws params::Error for parameters outside their declared ranges.
  explicit VgStrategy(const VgParams& params);
  PlanningOutput plan(const PlanningInput& input) override;
  void reset() override {}
  std::string name() const override { return "vg"; }
  const VgParams& params() const { return params_; }

 private:
  VgParams params_;
};

}  // namespace navbench::planner
