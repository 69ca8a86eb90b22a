#pragma once
// BotCrash: two robots touching with a high relative speed along the line between them.

#include <map>

#include "navbench/referee/rule.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

struct BotCrashConfig {
  bool enabled = true;
  // foul above this crash speed |(v_a - v_b) . u|, m/s
  double crash_speed_mps = kCrashSpeed_mps;
  // drawn when ||v_a| - |v_b|| is below this, m/s
  double drawn_speed_diff_mps = kCrashDrawnSpeedDiff_mps;
  // robots of a reported crash are skipped this long, s
  double cooldown_s = kCrashCooldown_s;
  // The SSL rules judge crashes between opponents only. A navigation benchmark also wants
  // to know when a team's own robots collide, so we judge those too by default.
  bool include_same_team = true;
};

class BotCrash final : public Rule {
 public:
  explicit BotCrash(BotCrashConfig config = {});

  std::string_view name() const override { return "bot_crash"; }
  // RUNNING and STOP: in HALT nobody may move, which HaltMotion judges.
  bool activeIn(GamePhase phase) const override;
  std::vector<GameEvent> update(const FrameFacts& facts) override;
  void reset() override;

 private:
  BotCrashConfig config_;
  // end of each robot's cooldown, sim time s
  std::map<RobotKey, double> skip_until_s_;
};

}  // namespace navbench::referee
