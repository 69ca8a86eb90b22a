#include "navbench/planner/strategies/state_source.hpp"

#include "navbench/planner/state_predictor.hpp"

namespace navbench::planner {

std::optional<ObstacleSet> VisionSource::obstacles(const PlanningInput& input,
                                                   const State2D& state) const {
  if (!params_.delay_margin) return std::nullopt;
  return withDelayMargin(input.obstacles, state, params_, input.limits);
}

RobotState SmithPredictorSource::state(const PlanningInput& input) const {
  const ActuatorModel model{input.limits, input.angular};
  return predictState(input.filtered, input.recent_commands, input.now_s, params_.delay_s, model);
}

}  // namespace navbench::planner
