#pragma once
// What navbench-sim reports when a run ends: the JSON of --summary-json (read by the
// experiment runner) and the one-line account on stderr.

#include <cstdint>
#include <map>
#include <string>

namespace navbench::simnode {

struct RunSummary {
  int exit_code = 0;
  std::string reason;
  std::int64_t frames = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::map<std::string, std::int64_t> rejected;  ///< bad input counts by kind
  std::int64_t bus_drops = 0;                    ///< datagrams the kernel dropped
};

/// The --summary-json document (keys: exit_code, reason, frames, sim_time_s, wall_time_s,
/// rejected, bus_drops), indented, with a final newline.
std::string summaryJson(const RunSummary& summary);

/// "N frames, S s sim in W s wall (Rx real time), K rejected inputs".
std::string summaryLine(const RunSummary& summary);

}  // namespace navbench::simnode
