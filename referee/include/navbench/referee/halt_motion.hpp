#pragma once
// HaltMotion: our own metric (the rules have no event for it). A robot still faster than a
// threshold more than 2 s after HALT. Counted once per robot per HALT.

#include <optional>
#include <set>

#include "navbench/common/params.hpp"
#include "navbench/referee/rule.hpp"

namespace navbench::referee {

// Each field's unit, range and source are in declare() (docs/parameters.md).
struct HaltMotionConfig {
  bool enabled = true;
  double speed_threshold_mps = 0.1;
  double grace_s = 2.0;

  template <class V>
  void declare(V& v) {
    v.flag("enabled", enabled, "judge this rule");
    v.number("speed_threshold_mps", speed_threshold_mps, "m/s", params::atLeast(0.0),
             "our own metric (the rules have no HALT event): a robot faster than this after "
             "the grace is still moving; 0.1 m/s is well above settled sim-truth jitter");
    v.number("grace_s", grace_s, "s", params::atLeast(0.0),
             "SSL rules, Halt: robots must stop; they get this long to brake");
  }
};

class HaltMotion final : public Rule {
 public:
  explicit HaltMotion(HaltMotionConfig config = {});

  std::string_view name() const override { return "halt_motion"; }
  bool activeIn(GamePhase phase) const override;  // HALT
  std::vector<GameEvent> update(const FrameFacts& facts) override;
  void reset() override;

 private:
  HaltMotionConfig config_;
  std::optional<double> halt_since_s_;
  std::set<RobotKey> reported_;
};

}  // namespace navbench::referee
