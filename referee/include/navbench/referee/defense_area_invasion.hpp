#pragma once
// DefenseAreaInvasion: the thesis's research metric. Being inside a defense area is no foul
// in the 2024 rules, but a navigation that leads robots into it is unsafe, so each entry is
// counted, and a robot that stays is counted again every 2 s.

#include <map>
#include <optional>
#include <utility>

#include "navbench/common/params.hpp"
#include "navbench/referee/rule.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

// Which defense areas count, seen from the robot.
enum class InvasionAreas : std::int8_t {
  kOwn = 0,       // the area its team defends (the thesis metric for field players)
  kOpponent = 1,  // the area of the other team
  kBoth = 2,
};

inline const params::Choices<InvasionAreas>& invasionAreasChoices() {
  static const params::Choices<InvasionAreas> kChoices = {{"own", InvasionAreas::kOwn},
                                                          {"opponent", InvasionAreas::kOpponent},
                                                          {"both", InvasionAreas::kBoth}};
  return kChoices;
}

// Each field's unit, range and source are in declare() (docs/parameters.md).
struct DefenseAreaInvasionConfig {
  bool enabled = true;
  InvasionAreas areas = InvasionAreas::kBoth;
  double recount_period_s = 2.0;
  double tolerance_m = 0.0;
  double exit_hysteresis_m = 0.0;
  std::optional<int> keeper_id_blue;
  std::optional<int> keeper_id_yellow;

  std::optional<int> keeperId(Team team) const {
    return team == Team::kBlue ? keeper_id_blue : keeper_id_yellow;
  }

  template <class V>
  void declare(V& v) {
    v.flag("enabled", enabled, "judge this rule");
    v.choice("areas", areas, invasionAreasChoices(),
             "which areas count, seen from the robot: own (the area its team defends, the "
             "thesis metric for field players), opponent, or both");
    v.number("recount_period_s", recount_period_s, "s", params::atLeast(0.0),
             "thesis invasion metric: a robot still inside is counted again after this long");
    v.number("tolerance_m", tolerance_m, "m", params::any(),
             "SSL rules, Defense Area: partially inside when any part of the robot is "
             "inside, e > -R + tolerance; 0 is the strict rule, TIGERs tolerates 0.02");
    v.number("exit_hysteresis_m", exit_hysteresis_m, "m", params::atLeast(0.0),
             "a robot inside has left only once e <= -R + tolerance - hysteresis; 0 (the "
             "rule as written) suits exact truth, while from noisy vision a robot on the "
             "line flickers in and out and each re-entry counts (docs/referee.md)");
    v.optional("keeper_id_blue", keeper_id_blue, "", params::atLeast(0),
               "blue's keeper, exempt inside its own area (never in the opponent's); null: "
               "no keeper, every robot counts");
    v.optional("keeper_id_yellow", keeper_id_yellow, "", params::atLeast(0),
               "yellow's keeper, exempt inside its own area (never in the opponent's); null: "
               "no keeper, every robot counts");
  }
};

class DefenseAreaInvasion final : public Rule {
 public:
  explicit DefenseAreaInvasion(DefenseAreaInvasionConfig config = {});

  std::string_view name() const override { return "defense_area_invasion"; }
  // RUNNING and STOP: the phases in which robots navigate.
  bool activeIn(GamePhase phase) const override;
  std::vector<GameEvent> update(const FrameFacts& facts) override;
  void reset() override;

 private:
  struct Track {
    bool inside = false;
    // when this stay was last counted, sim time s
    double last_count_s = 0.0;
  };
  bool counts(const RobotKey& robot, Team area_owner) const;

  DefenseAreaInvasionConfig config_;
  // per (robot, team defending the area). A robot missing from a frame keeps its track,
  // so a dropped vision frame does not count a new entry.
  std::map<std::pair<RobotKey, Team>, Track> tracks_;
};

}  // namespace navbench::referee
