#pragma once
// BotTooFastInStop: in STOP, after a grace, a robot faster than 1.5 m/s for more than 0.3 s.
// Counted once per robot per stoppage.

#include <map>
#include <optional>
#include <set>

#include "navbench/common/params.hpp"
#include "navbench/referee/rule.hpp"

namespace navbench::referee {

// Each field's unit, range and source are in declare() (docs/parameters.md).
struct BotTooFastInStopConfig {
  bool enabled = true;
  double speed_limit_mps = 1.5;
  double grace_s = 2.0;
  double persistence_s = 0.3;

  template <class V>
  void declare(V& v) {
    v.flag("enabled", enabled, "judge this rule");
    v.number("speed_limit_mps", speed_limit_mps, "m/s", params::atLeast(0.0),
             "SSL rules, Stop / Robot Stop Speed: robots move at most this fast during STOP");
    v.number("grace_s", grace_s, "s", params::atLeast(0.0),
             "SSL rules, Stop: braking time after STOP before the limit applies");
    v.number("persistence_s", persistence_s, "s", params::atLeast(0.0),
             "TIGERs bot-stop-speed detector: the violation must last longer than this; "
             "counted once per robot per stoppage");
  }
};

class BotTooFastInStop final : public Rule {
 public:
  explicit BotTooFastInStop(BotTooFastInStopConfig config = {});

  std::string_view name() const override { return "bot_too_fast_in_stop"; }
  bool activeIn(GamePhase phase) const override;  // STOP
  std::vector<GameEvent> update(const FrameFacts& facts) override;
  void reset() override;

 private:
  BotTooFastInStopConfig config_;
  std::optional<double> stoppage_since_s_;
  // first frame of each robot's current violation, sim time s
  std::map<RobotKey, double> too_fast_since_s_;
  std::set<RobotKey> reported_;
};

}  // namespace navbench::referee
