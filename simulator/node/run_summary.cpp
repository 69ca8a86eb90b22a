#include "run_summary.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

namespace navbench::simnode {

std::string summaryJson(const RunSummary& s) {
  nlohmann::json summary = {{"exit_code", s.exit_code},     {"reason", s.reason},
                            {"frames", s.frames},           {"sim_time_s", s.sim_time_s},
                            {"wall_time_s", s.wall_time_s}, {"rejected", s.rejected},
                            {"bus_drops", s.bus_drops}};
  return summary.dump(2) + "\n";
}

std::string summaryLine(const RunSummary& s) {
  std::int64_t rejected = 0;
  for (const auto& [kind, count] : s.rejected) rejected += count;
  std::ostringstream out;
  out << s.frames << " frames, " << s.sim_time_s << " s sim in " << s.wall_time_s << " s wall ("
      << (s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0) << "x real time), " << rejected
      << " rejected inputs";
  return out.str();
}

}  // namespace navbench::simnode
