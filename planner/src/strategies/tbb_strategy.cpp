#include <algorithm>
#include <utility>
#include <vector>

#include "navbench/planner/heading.hpp"
#include "navbench/planner/strategies/tbb.hpp"

namespace navbench::planner {

namespace {

DrivableBox drivableBox(const FieldGeometry& field) {
  const Vec2 half(field.halfLength() + field.boundary_width_m - field.robot_radius_m,
                  field.halfWidth() + field.boundary_width_m - field.robot_radius_m);
  return {-half, half};
}

// With nothing free the sampler drives the candidate that collides latest, for the next
// cycles to find a way; past its first collision that candidate runs on through the
// obstacle, which is no plan at all. The published plan ends there.
void endAtFirstCollision(std::vector<TrajectoryPoint>& samples, const CandidateScore& check) {
  if (!check.collides) return;
  std::size_t keep = 1;
  while (keep < samples.size() && samples[keep].t_s < check.first_collision_s) ++keep;
  samples.resize(std::max<std::size_t>(keep, std::min<std::size_t>(2, samples.size())));
}

}  // namespace

TbbVisionConfig tbbDefaults() {
  TbbVisionConfig config;
  // TBB's plan starts at the vision state, which is one loop delay old by the time its
  // command acts: "now" on the plan is the command-to-vision delay plus the one cycle the
  // command holds. Measured on navbench-sim (./navbench calibrate-delay: 0.0794 s, the
  // thesis's 0.082 s): (0.0794 + 1/60) * 60 = 5.8, so 6 cycles (docs/strategies.md,
  // "TBB's command time base"). It was 4, from the vision latency alone.
  config.navigator.command_lookahead_cycles = 6.0;
  config.source.delay_margin = true;
  return config;
}

TbbStrategy::TbbStrategy(std::string name, const TbbSamplerParams& sampler, double sample_dt_s,
                         std::unique_ptr<StateSource> source, std::unique_ptr<Navigator> navigator,
                         std::uint64_t seed)
    : name_(std::move(name)),
      sampler_(sampler, seed),
      sample_dt_s_(sample_dt_s),
      source_(std::move(source)),
      navigator_(std::move(navigator)) {
  params::check(sampler, name_);
  if (!(sample_dt_s_ > 0.0)) throw params::Error(name_ + ": sample_dt_s: must be > 0");
}

void TbbStrategy::reset() {
  sampler_.reset();
  navigator_->reset();
  last_ = SamplerResult();
}

PlanningOutput TbbStrategy::plan(const PlanningInput& input) {
  validatePlanningInput(input, name_);
  const RobotState source = source_->state(input);
  const State2D measured{source.position_m, source.velocity_mps};
  const State2D start = navigator_->planFrom(measured, input.now_s);
  // Plain TBB cannot see where the robot really is, but it knows its loop stops late: its
  // source grows the static obstacles by that excess; the others plan on them as given.
  const std::optional<ObstacleSet> grown = source_->obstacles(input, measured);
  last_ = sampler_.plan(start, {input.target_position_m, input.target_velocity_mps},
                        grown ? *grown : input.obstacles, input.limits, drivableBox(input.field));

  PlanningOutput out;
  const double lookahead_s = navigator_->lookahead(input);
  out.command_velocity_mps = navigator_->command(last_.path, measured, input);
  out.command_omega_radps = headingCommand(source.heading_rad, source.yaw_rate_radps,
                                           input.target_heading_rad, input.angular, lookahead_s);
  out.planned_from = start;
  out.samples = sampleTrajectory(last_.path, sample_dt_s_);
  if (!last_.valid) endAtFirstCollision(out.samples, last_.check);
  out.reference_position_m = start.position_m;
  out.reference_velocity_mps = start.velocity_mps;
  out.estimated_time_to_goal_s = last_.path.duration();
  out.goal_moved = last_.goal_moved;
  out.start_escaped = last_.start_escaped;
  out.status = planStatusOf(last_.valid, false, out.start_escaped, out.goal_moved);
  return out;
}

}  // namespace navbench::planner
