#pragma once
// HaltMotion: our own metric (the rules have no event for it). A robot still faster than a
// threshold more than 2 s after HALT. Counted once per robot per HALT.

#include <optional>
#include <set>

#include "navbench/referee/rule.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

struct HaltMotionConfig {
  bool enabled = true;
  // a robot faster than this is moving, m/s
  double speed_threshold_mps = kHaltMotionSpeed_mps;
  // braking time after HALT, s
  double grace_s = kHaltGrace_s;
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
