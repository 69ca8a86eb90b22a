#pragma once
// The referee's settings from its command line: --division (the field), --params FILE
// (--config FILE is the same file under its old name), --set KEY=VALUE (repeatable) and
// --print-defaults (docs/parameters.md, docs/referee.md).

#include <string>

#include "navbench/node/args.hpp"
#include "navbench/referee/config_file.hpp"

namespace navbench::referee_node {

// Declares --config, --params, --set and --print-defaults (--division is the caller's).
void declareSettingsOptions(node::Args& args);

// The settings in force: the defaults, then the file, then each --set. Throws
// params::Error naming the file and line or the override, std::invalid_argument for a
// bad --division or for both --config and --params.
referee::RefereeSettings settingsFromArgs(const node::Args& args);

}  // namespace navbench::referee_node
