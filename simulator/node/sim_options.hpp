#pragma once
// navbench-sim's command line. The world and sensor parameters are SimConfig's declared
// fields (sim/config.hpp): --params FILE and --set KEY=VALUE reach every one of them, and
// the old options (--vmax, --division, ...) are shorthands that set one declared field,
// with the default, unit and doc of its declaration. The order (docs/simulator.md):
// the --realism preset, then --params, then the shorthands, then each --set, so an
// explicit value always wins.

#include <chrono>
#include <string>
#include <vector>

#include "navbench/common/param_tree.hpp"
#include "navbench/node/args.hpp"

namespace navbench::simnode {

/// One shorthand option and the declared parameter it sets.
struct Shorthand {
  const char* option;  ///< "vmax" (--vmax)
  const char* key;     ///< "world.limits.vmax_mps"
};
const std::vector<Shorthand>& simShorthands();

/// Declares every navbench-sim option.
void declareSimOptions(node::Args& args);

/// The parameter tree of the run: --params, then the shorthands given, then every --set.
/// Throws params::Error naming the file and line, the option or the override.
params::Node simOverrides(const node::Args& args);

/// The options of the run itself (not world or sensor parameters).
struct RunSettings {
  bool lockstep = true;
  std::vector<std::string> participants;
  double duration_s = 0.0;  ///< 0: until SIM_CONTROL stop or a signal
  std::chrono::milliseconds deadline{5000};
  std::chrono::milliseconds ready_timeout{30000};
  std::string summary_path;
  std::string lcm_url;
  std::string realism_preset;
};
/// Throws std::invalid_argument for a bad value, naming the option.
RunSettings runSettings(const node::Args& args);

}  // namespace navbench::simnode
