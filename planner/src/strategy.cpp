// The input check of the NavigationStrategy::plan contract (strategy.hpp).
#include "navbench/planner/strategy.hpp"

#include <cmath>
#include <stdexcept>

namespace navbench::planner {
namespace {

void requireFinite(bool ok, const std::string& strategy, const char* field) {
  if (!ok) {
    throw std::invalid_argument(strategy + ": non-finite or invalid planning input field '" +
                                field + "'");
  }
}

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
bool finite(const RobotState& s) {
  return finite(s.position_m) && finite(s.velocity_mps) && std::isfinite(s.heading_rad) &&
         std::isfinite(s.yaw_rate_radps);
}

}  // namespace

void validatePlanningInput(const PlanningInput& input, const std::string& strategy) {
  requireFinite(std::isfinite(input.now_s), strategy, "now_s");
  requireFinite(std::isfinite(input.cycle_dt_s) && input.cycle_dt_s > 0.0, strategy, "cycle_dt_s");
  requireFinite(finite(input.vision), strategy, "vision");
  requireFinite(finite(input.filtered), strategy, "filtered");
  for (const SentCommand& c : input.recent_commands) {
    requireFinite(std::isfinite(c.t_s) && finite(c.velocity_mps) && std::isfinite(c.omega_radps),
                  strategy, "recent_commands");
  }
  requireFinite(finite(input.target_position_m), strategy, "target_position_m");
  requireFinite(finite(input.target_velocity_mps), strategy, "target_velocity_mps");
  requireFinite(std::isfinite(input.target_heading_rad), strategy, "target_heading_rad");
  try {
    validate(input.limits);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(strategy + ": " + e.what());
  }
  requireFinite(std::isfinite(input.angular.omega_max_radps) && input.angular.omega_max_radps > 0.0,
                strategy, "angular.omega_max_radps");
  requireFinite(
      std::isfinite(input.angular.alpha_max_radps2) && input.angular.alpha_max_radps2 > 0.0,
      strategy, "angular.alpha_max_radps2");
}

}  // namespace navbench::planner
