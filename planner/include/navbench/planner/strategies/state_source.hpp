#pragma once
// Where a TBB-family strategy believes the robot is: the raw vision state (TBB, thesis 3.3),
// or the Smith prediction over the commands in flight (TBBES, TBBES-FB; thesis 3.4,
// state_predictor.hpp). A source that knows its state is stale may also change the
// obstacles it is planned against: plain TBB grows the static ones by its loop's late
// braking (delay_margin.hpp).

#include <optional>

#include "navbench/common/params.hpp"
#include "navbench/planner/delay_margin.hpp"
#include "navbench/planner/strategy.hpp"

namespace navbench::planner {

class StateSource {
 public:
  virtual ~StateSource() = default;
  /// The robot's state to plan from this cycle.
  virtual RobotState state(const PlanningInput& input) const = 0;
  /// The obstacles to plan against from `state` when the source changes them; nullopt: the
  /// input's obstacles as given.
  virtual std::optional<ObstacleSet> obstacles(const PlanningInput& input,
                                               const State2D& state) const {
    (void)input;
    (void)state;
    return std::nullopt;
  }
};

/// TBB: the latest vision detection as the current state, and (delay_margin) the static
/// obstacles grown by the extra stopping distance of the delayed loop.
class VisionSource final : public StateSource {
 public:
  explicit VisionSource(const DelayMarginParams& params) : params_(params) {}
  RobotState state(const PlanningInput& input) const override { return input.vision; }
  std::optional<ObstacleSet> obstacles(const PlanningInput& input,
                                       const State2D& state) const override;

 private:
  DelayMarginParams params_;
};

struct SmithPredictorParams {
  double delay_s = 0.082;

  template <class V>
  void declare(V& v) {
    v.number("delay_s", delay_s, "s", params::between(0.0, 1.0),
             "Smith predictor window: command-to-vision delay (thesis: 0.082)");
  }
};

/// TBBES: the commands stamped within the last delay_s replayed on the filtered state through
/// the accel-limited actuator model: the state the robot will have when the command computed
/// now takes effect.
class SmithPredictorSource final : public StateSource {
 public:
  explicit SmithPredictorSource(const SmithPredictorParams& params) : params_(params) {}
  RobotState state(const PlanningInput& input) const override;

 private:
  SmithPredictorParams params_;
};

}  // namespace navbench::planner
