#include "navbench/node/param_options.hpp"

namespace navbench::node {

void declareParamOptions(Args& args, const std::string& what) {
  args.option("params", "", "YAML file of " + what + " parameters (--print-defaults shows them)");
  args.repeated("set", "KEY=VALUE: one " + what + " parameter, after --params (dotted keys)");
  args.flag("print-defaults", "print the " + what + " parameters with their docs, then exit");
}

params::Node paramTree(const Args& args) {
  params::Node tree;
  if (!args.str("params").empty()) tree = params::loadYamlFile(args.str("params"));
  for (const auto& assignment : args.values("set")) params::applyOverride(tree, assignment);
  return tree;
}

bool printDefaultsRequested(const Args& args) { return args.on("print-defaults"); }

}  // namespace navbench::node
