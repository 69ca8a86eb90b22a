#pragma once
// How a TBB-family strategy turns its plan into a command (thesis 3.3-3.4): the planned
// velocity some cycles ahead (feed-forward: TBB, TBBES), or that plus feedback on the error
// to a tracked reference (TBBES-FB, thesis future work).
//
// Commands ahead: the robot's controller ramps from its current velocity toward the command
// at its acceleration limit, so commanding v(0) (the velocity it already has) would never
// accelerate it, while v(cycle) makes it follow the planned acceleration until the next
// command replaces this one.

#include <optional>

#include "navbench/common/params.hpp"
#include "navbench/planner/strategy.hpp"
#include "navbench/planner/trajectory_path.hpp"

namespace navbench::planner {

class Navigator {
 public:
  virtual ~Navigator() = default;
  /// The state this cycle plans from, given the one the state source measured.
  virtual State2D planFrom(const State2D& measured, double now_s) = 0;
  /// The command for this cycle from `plan` (made from planFrom's state); remembers what the
  /// next cycle needs.
  virtual Vec2 command(const TrajectoryPath& plan, const State2D& measured,
                       const PlanningInput& input) = 0;
  /// How far ahead on the plan the command (and the heading's rate) is read, s.
  virtual double lookahead(const PlanningInput& input) const = 0;
  /// Forgets everything carried between cycles.
  virtual void reset() = 0;
};

struct FeedForwardParams {
  double command_lookahead_cycles = 1.0;

  template <class V>
  void declare(V& v) {
    v.number("command_lookahead_cycles", command_lookahead_cycles, "cycles", params::atLeast(0.0),
             "the command is the planned velocity this many cycles ahead");
  }
};

/// The planned velocity command_lookahead_cycles ahead; plans from the measured state.
class FeedForwardNavigator final : public Navigator {
 public:
  explicit FeedForwardNavigator(const FeedForwardParams& params) : params_(params) {}
  State2D planFrom(const State2D& measured, double) override { return measured; }
  Vec2 command(const TrajectoryPath& plan, const State2D& measured,
               const PlanningInput& input) override;
  double lookahead(const PlanningInput& input) const override {
    return params_.command_lookahead_cycles * input.cycle_dt_s;
  }
  void reset() override {}

 private:
  FeedForwardParams params_;
};

struct FeedbackParams {
  FeedForwardParams feed_forward;
  double position_gain_per_s = 2.0;
  double velocity_gain = 0.3;
  double resync_position_error_m = 0.15;
  double resync_velocity_error_mps = 0.8;

  template <class V>
  void declare(V& v) {
    feed_forward.declare(v);
    v.number("position_gain_per_s", position_gain_per_s, "1/s", params::atLeast(0.0),
             "feedback: command per metre of position error to the reference");
    v.number("velocity_gain", velocity_gain, "", params::atLeast(0.0),
             "feedback: command per m/s of velocity error");
    v.number("resync_position_error_m", resync_position_error_m, "m", params::atLeast(0.0),
             "beyond this position error the reference is dropped and planning restarts from "
             "the predicted state");
    v.number("resync_velocity_error_mps", resync_velocity_error_mps, "m/s", params::atLeast(0.0),
             "likewise for the velocity error");
  }
};

/// Keeps its last plan as a reference. While the measured state is within the resync errors
/// of the reference at now, it plans on from the reference (so the plan stays consistent)
/// and adds position_gain * position error + velocity_gain * velocity error to the
/// feed-forward command (capped at the speed limit); beyond them it re-plans from the
/// measured state with no feedback. Re-planning from the measured state every cycle instead
/// would make the reference equal the measurement and leave nothing to correct.
class FeedbackNavigator final : public Navigator {
 public:
  explicit FeedbackNavigator(const FeedbackParams& params) : params_(params) {}
  State2D planFrom(const State2D& measured, double now_s) override;
  Vec2 command(const TrajectoryPath& plan, const State2D& measured,
               const PlanningInput& input) override;
  double lookahead(const PlanningInput& input) const override {
    return params_.feed_forward.command_lookahead_cycles * input.cycle_dt_s;
  }
  void reset() override;
  bool tracking() const { return tracking_; }

 private:
  FeedbackParams params_;
  std::optional<TrajectoryPath> reference_path_;  ///< the last plan...
  double reference_t0_s_ = 0.0;                   ///< ...and the time its t = 0 was
  bool tracking_ = false;                         ///< this cycle plans from the reference
  State2D start_;                                 ///< this cycle's planFrom state
};

}  // namespace navbench::planner
