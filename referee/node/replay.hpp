#pragma once
// navbench-referee --replay: judges a recorded log offline with the same Judge as the
// live node, in log order.

#include <iosfwd>
#include <string>

#include "judge.hpp"

namespace navbench::referee_node {

struct ReplayOptions {
  std::string log_path;
  // one JSON object per event on stdout; otherwise one human-readable line per event
  bool json_lines = false;
  // when set, a copy of the log with GAME_EVENT and REFEREE inserted after each judged frame
  std::string out_path;
  // REFEREE follows every VISION frame instead of every SIM_TRUTH frame (--tick vision, as
  // the live node on an external simulator): for logs without SIM_TRUTH (converted SSL
  // logs, runs on an external simulator)
  bool vision_tick = false;
};

// Returns the exit code: 0 when the log was read (a truncated or corrupt tail is a warning
// on `err`), 1 when it cannot be read at all or the output cannot be written.
int runReplay(const ReplayOptions& options, Judge& judge, node::BadInputReport& report,
              std::ostream& out, std::ostream& err);

}  // namespace navbench::referee_node
