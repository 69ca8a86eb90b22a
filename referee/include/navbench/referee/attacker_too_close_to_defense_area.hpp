#pragma once
// AttackerTooCloseToDefenseArea: in STOP, after a grace, no robot's body may be within
// 0.2 m of the opponent's defense area. Counted once per robot per stoppage.

#include <optional>
#include <set>

#include "navbench/common/params.hpp"
#include "navbench/referee/rule.hpp"

namespace navbench::referee {

// Each field's unit, range and source are in declare() (docs/parameters.md).
struct AttackerTooCloseToDefenseAreaConfig {
  bool enabled = true;
  double margin_m = 0.2;
  double grace_s = 2.0;

  template <class V>
  void declare(V& v) {
    v.flag("enabled", enabled, "judge this rule");
    // With e the centre's signed distance, the rule is broken when -e - R < margin.
    v.number("margin_m", margin_m, "m", params::atLeast(0.0),
             "SSL rules, Robot Too Close To Opponent Defense Area: during STOP a robot's body "
             "keeps this distance from the opponent's area (broken when e > -(R + margin))");
    v.number("grace_s", grace_s, "s", params::atLeast(0.0),
             "SSL rules / TIGERs: time after STOP to get clear of the area before the rule "
             "applies");
  }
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
