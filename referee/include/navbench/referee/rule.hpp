#pragma once
// The extension point of the referee: one class per rule (see docs/referee.md).

#include <string_view>
#include <vector>

#include "navbench/referee/frame.hpp"
#include "navbench/referee/game_event.hpp"
#include "navbench/referee/game_state.hpp"

namespace navbench::referee {

class Rule {
 public:
  virtual ~Rule() = default;

  // The registry name, e.g. "bot_crash".
  virtual std::string_view name() const = 0;

  // The Referee calls update() only in the phases for which this returns true.
  virtual bool activeIn(GamePhase phase) const = 0;

  // Judges one frame; zero or more events. Frames arrive in time order.
  virtual std::vector<GameEvent> update(const FrameFacts& facts) = 0;

  // Forgets all history, as if newly constructed.
  virtual void reset() = 0;
};

}  // namespace navbench::referee
