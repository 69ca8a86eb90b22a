#pragma once
// AttackerTooCloseToDefenseArea: in STOP, after a grace, no robot's body may be within
// 0.2 m of the opponent's defense area. Counted once per robot per stoppage.

#include <optional>
#include <set>

#include "navbench/referee/rule.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

struct AttackerTooCloseToDefenseAreaConfig {
  bool enabled = true;
  // required gap between the robot's body and the opponent's area, m. With e the centre's
  // signed distance, the rule is broken when -e - R < margin, i.e. e > -(R + margin).
  double margin_m = kOpponentDefenseAreaMargin_m;
  // time after STOP before the rule applies, s
  double grace_s = kDefenseAreaMarginGrace_s;
};

class AttackerTooCloseToDefenseArea final : public Rule {
 public:
  explicit AttackerTooCloseToDefenseArea(AttackerTooCloseToDefenseAreaConfig config = {});

  std::string_view name() const override { return "attacker_too_close_to_defense_area"; }
  bool activeIn(GamePhase phase) const override;  // STOP
  std::vector<GameEvent> update(const FrameFacts& facts) override;
  void reset() override;

 private:
  AttackerTooCloseToDefenseAreaConfig config_;
  // phase_since_s of the stoppage the set below belongs to
  std::optional<double> stoppage_since_s_;
  std::set<RobotKey> reported_;
};

}  // namespace navbench::referee
