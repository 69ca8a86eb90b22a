#pragma once
// VG: visibility graph + Dijkstra + the discrete navigator (thesis section 3.2).
//
// Each cycle the path is re-planned from the robot's filtered position over the obstacle
// polygons at t = 0 (robots where they are now). The navigator then commands a velocity
// vector toward the next waypoint whose length is scaled with the distance to that waypoint
// and clamped to [min_speed, max_speed], so the robot slows down at every waypoint switch;
// a waypoint counts as reached within switch_radius_m. There is no trajectory: the samples
// are the waypoint path timed by rolling the same navigator law out on a point robot.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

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

  template <class F>
  void forEachParam(F&& f) {
    f("min_speed_mps", min_speed_mps,
      "speed floor toward an intermediate waypoint (and toward the goal until it is within "
      "min_speed / gain), m/s");
    f("max_speed_mps", max_speed_mps, "speed ceiling, m/s; the task's limit caps it further");
    f("speed_gain_per_s", speed_gain_per_s,
      "commanded speed per metre to the current waypoint, 1/s");
    f("approach_decel_mps2", approach_decel_mps2,
      "the speed also stays below sqrt(2 a d), a braking curve to each waypoint, m/s^2");
    f("switch_radius_m", switch_radius_m, "an intermediate waypoint is reached within this, m");
    f("circle_sides", circle_sides, "robots become circumscribing N-gons");
    f("vertex_margin_m", vertex_margin_m,
      "polygons grow this much beyond the inflated obstacles, m");
    f("sample_dt_s", sample_dt_s, "spacing of the timed path samples, s");
    f("arrival_tolerance_m", arrival_tolerance_m,
      "the timed rollout ends this close to the goal, m");
    f("max_rollout_s", max_rollout_s, "the timed rollout stops after this long, s");
  }
  void validate(const std::string& strategy) const;
};

/// The discrete navigator's law: the velocity command at `position_m` for the waypoint path
/// `waypoints_m` (start first), skipping intermediate waypoints within the switch radius.
/// `next_index` returns the index of the waypoint aimed at. Pure; for tests and the rollout.
Vec2 discreteNavigatorCommand(const std::vector<Vec2>& waypoints_m, const Vec2& position_m,
                              const VgParams& params, double vmax_mps, std::size_t& next_index);

class VgStrategy final : public NavigationStrategy {
 public:
  explicit VgStrategy(const VgParams& params);
  PlanningOutput plan(const PlanningInput& input) override;
  void reset() override {}
  std::string name() const override { return "vg"; }
  const VgParams& params() const { return params_; }

 private:
  VgParams params_;
};

/// Registry hooks (strategy_registry.cpp).
std::unique_ptr<NavigationStrategy> makeVgStrategy(const YAML::Node& params, std::uint64_t seed);
std::string vgDefaultsYaml();

}  // namespace navbench::planner
