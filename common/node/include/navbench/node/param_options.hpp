#pragma once
// The parameter options every node has (docs/parameters.md): --params FILE (YAML),
// --set KEY=VALUE (repeatable, applied after the file, in order) and --print-defaults.
// They feed the one parameter mechanism (common/params.hpp): a node builds its part's
// configuration with params::read(config, paramTree(args)).

#include <string>

#include "navbench/common/param_tree.hpp"
#include "navbench/node/args.hpp"

namespace navbench::node {

// Declares --params, --set and --print-defaults; `what` names the configured part in help.
void declareParamOptions(Args& args, const std::string& what);
// The tree of --params (a null tree without it) with every --set applied. Throws
// params::Error naming the file and line or the override.
params::Node paramTree(const Args& args);
bool printDefaultsRequested(const Args& args);

}  // namespace navbench::node
