#pragma once
// Referee: validation + shared facts + the enabled rules + the game-state reducer.
// Knows nothing of LCM; the node feeds it frames and commands and publishes what it returns.

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/common/params.hpp"
#include "navbench/referee/frame.hpp"
#include "navbench/referee/game_event.hpp"
#include "navbench/referee/game_state.hpp"
#include "navbench/referee/rule.hpp"
#include "navbench/referee/rule_registry.hpp"

namespace navbench::referee {

// Each field's unit, range and source are in declare() (docs/parameters.md).
struct RefereeConfig {
  // from the command line (--division), not a parameter
  FieldGeometry field;
  double contact_distance_m = kContactDistance_m;
  GamePhase initial_phase = GamePhase::kRunning;
  ReducerConfig reducer;
  RulesConfig rules;

  template <class V>
  void declare(V& v) {
    v.number("contact_distance_m", contact_distance_m, "m", params::above(0.0),
             "TIGERs bot-crash detector: robots touch when their centres are within 2 R x "
             "1.1, the hulls with 10 % tolerance (thesis: rounded to 0.2 m)");
    v.choice("initial_phase", initial_phase, gamePhaseChoices(),
             "phase before the first command: benchmark runs often have no scripted "
             "commands, and their robots navigate, so the game starts RUNNING");
    v.section("reducer", reducer,
              "the game controller: fouls and cards (SSL rules, Fouls, Yellow Card, Red Card)");
    v.section("rules", rules, "one section per rule, each with its own enabled flag");
  }
};

using RejectionCounts = std::array<long, kRejectReasonCount>;

class Referee {
 public:
  // Throws params::Error (a std::invalid_argument) naming a field out of its range, or
  // std::invalid_argument for a field geometry without a positive robot radius.
  explicit Referee(RefereeConfig config = {});

  // Judges one frame and returns its events, in registry order. Observations that cannot
  // be judged are dropped and reported in lastRejections(); a frame with a NaN time or a
  // time before the previous frame is dropped whole.
  std::vector<GameEvent> step(const RefereeFrame& frame);

  // Applies a HALT / STOP / START. Returns false (and counts kNonFiniteTime) if time_s is
  // not finite.
  bool command(Command command, double time_s);

  const GameControllerState& state() const { return state_; }
  // Rejections of the latest step() or command().
  const std::vector<Rejection>& lastRejections() const { return last_rejections_; }
  // All rejections since construction or reset(), by reason.
  const RejectionCounts& rejectionCounts() const { return rejection_counts_; }
  long rejectionCount(RejectReason reason) const;
  // Names of the enabled rules, in the order they run.
  std::vector<std::string> ruleNames() const;
  const RefereeConfig& config() const { return config_; }

  // Back to the initial state, all rule history forgotten.
  void reset();

 private:
  void reject(RejectReason reason, const std::optional<RobotKey>& robot = std::nullopt);

  RefereeConfig config_;
  std::vector<std::unique_ptr<Rule>> rules_;
  GameControllerState state_;
  std::optional<double> last_frame_time_s_;
  // velocities of the previous judged frame, for RobotFacts::approach_velocity_mps
  std::map<RobotKey, Vec2> previous_velocity_mps_;
  std::vector<Rejection> last_rejections_;
  RejectionCounts rejection_counts_{};
};

}  // namespace navbench::referee
