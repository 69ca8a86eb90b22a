#pragma once
// BotCrash: two robots touching with a high relative speed along the line between them.

#include <map>

#include "navbench/common/params.hpp"
#include "navbench/referee/rule.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

// Each field's unit, range and source are in declare() (docs/parameters.md).
struct BotCrashConfig {
  bool enabled = true;
  double crash_speed_mps = 1.5;
  double drawn_speed_diff_mps = 0.3;
  double cooldown_s = 2.0;
  bool include_same_team = true;

  template <class V>
  void declare(V& v) {
    v.flag("enabled", enabled, "judge this rule");
    v.number("crash_speed_mps", crash_speed_mps, "m/s", params::atLeast(0.0),
             "SSL rules, Crashing: a foul when the relative velocity projected onto the line "
             "between the centres, |(v_a - v_b) . u|, exceeds this");
    v.number("drawn_speed_diff_mps", drawn_speed_diff_mps, "m/s", params::atLeast(0.0),
             "SSL rules, Crashing: when the absolute speeds differ by less than this, both "
             "teams are charged (drawn crash); otherwise the faster robot is the violator");
    v.number("cooldown_s", cooldown_s, "s", params::atLeast(0.0),
             "TIGERs bot-crash detector: the robots of a reported crash are not judged again "
             "for this long, so one collision yields one event");
    v.flag("include_same_team", include_same_team,
           "also judge crashes between robots of one team: the SSL rules judge opponents "
           "only (false), but in a navigation benchmark a team's own collisions are failures "
           "too");
  }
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
