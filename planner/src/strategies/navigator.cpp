#include "navbench/planner/strategies/navigator.hpp"

namespace navbench::planner {
namespace {

Vec2 capSpeed(const Vec2& v, double vmax) {
  const double n = v.norm();
  return n > vmax ? Vec2(v * (vmax / n)) : v;
}

}  // namespace

Vec2 FeedForwardNavigator::command(const TrajectoryPath& plan, const State2D& /*measured*/,
                                   const PlanningInput& input) {
  return plan.velocity(lookahead(input));
}

State2D FeedbackNavigator::planFrom(const State2D& measured, double now_s) {
  tracking_ = false;
  start_ = measured;
  if (reference_path_) {
    const TrajectoryPoint ref = reference_path_->at(now_s - reference_t0_s_);
    if ((ref.position_m - measured.position_m).norm() <= params_.resync_position_error_m &&
        (ref.velocity_mps - measured.velocity_mps).norm() <= params_.resync_velocity_error_mps) {
      start_ = {ref.position_m, ref.velocity_mps};
      tracking_ = true;
    }
  }
  return start_;
}

Vec2 FeedbackNavigator::command(const TrajectoryPath& plan, const State2D& measured,
                                const PlanningInput& input) {
  Vec2 command = plan.velocity(lookahead(input));
  if (tracking_) {
    const Vec2 position_error = start_.position_m - measured.position_m;
    const Vec2 velocity_error = start_.velocity_mps - measured.velocity_mps;
    command +=
        params_.position_gain_per_s * position_error + params_.velocity_gain * velocity_error;
    command = capSpeed(command, input.limits.vmax_mps);
  }
  reference_path_ = plan;
  reference_t0_s_ = input.now_s;
  return command;
}

void FeedbackNavigator::reset() {
  reference_path_.reset();
  reference_t0_s_ = 0.0;
  tracking_ = false;
}

}  // namespace navbench::planner
