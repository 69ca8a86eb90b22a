#pragma once
// BotTooFastInStop: in STOP, after a grace, a robot faster than 1.5 m/s for more than 0.3 s.
// Counted once per robot per stoppage.

#include <map>
#include <optional>
#include <set>

#include "navbench/referee/rule.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

struct BotTooFastInStopConfig {
  bool enabled = true;
  // speed limit in STOP, m/s
  double speed_limit_mps = kStopSpeedLimit_mps;
  // time after STOP before the limit applies, s
  double grace_s = kStopGrace_s;
  // the violation must last longer than this, s
  double persistence_s = kStopSpeedPersistence_s;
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
