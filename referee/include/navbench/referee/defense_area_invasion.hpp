#pragma once
// DefenseAreaInvasion: the thesis's research metric. Being inside a defense area is no foul
// in the 2024 rules, but a navigation that leads robots into it is unsafe, so each entry is
// counted, and a robot that stays is counted again every 2 s.

#include <map>
#include <optional>
#include <utility>

#include "navbench/referee/rule.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

// Which defense areas count, seen from the robot.
enum class InvasionAreas : std::int8_t {
  kOwn = 0,       // the area its team defends (the thesis metric for field players)
  kOpponent = 1,  // the area of the other team
  kBoth = 2,
};

struct DefenseAreaInvasionConfig {
  bool enabled = true;
  InvasionAreas areas = InvasionAreas::kBoth;
  // a robot still inside is counted again after this long, s
  double recount_period_s = kInvasionRecount_s;
  // partially inside when e > -R + tolerance (TIGERs uses 0.02), m
  double tolerance_m = kInvasionTolerance_m;
  // A robot inside counts as having left only once e <= -R + tolerance - exit_hysteresis,
  // m. 0 (the rule as written) suits exact truth; from noisy vision a robot on the line
  // flickers in and out and each re-entry is counted (docs/referee.md measures it).
  double exit_hysteresis_m = 0.0;
  // Each team's keeper is exempt inside its own area (never in the opponent's). None: no
  // keeper, every robot counts.
  std::optional<int> keeper_id_blue;
  std::optional<int> keeper_id_yellow;

  std::optional<int> keeperId(Team team) const {
    return team == Team::kBlue ? keeper_id_blue : keeper_id_yellow;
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
