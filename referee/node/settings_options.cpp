#include "settings_options.hpp"

#include <stdexcept>

#include "navbench/node/param_options.hpp"

namespace navbench::referee_node {

void declareSettingsOptions(node::Args& args) {
  args.option("config", "",
              "YAML file: rules on/off, thresholds, keeper, vision filter "
              "(the same as --params)");
  node::declareParamOptions(args, "referee");
}

referee::RefereeSettings settingsFromArgs(const node::Args& args) {
  const FieldGeometry field = FieldGeometry::byDivision(args.str("division"));
  const std::string config = args.str("config");
  if (config.empty()) return referee::readRefereeSettings(node::paramTree(args), field);
  if (!args.str("params").empty()) {
    throw std::invalid_argument("--config is another name for --params: give one of them");
  }
  params::Node tree = params::loadYamlFile(config);
  for (const std::string& assignment : args.values("set")) params::applyOverride(tree, assignment);
  return referee::readRefereeSettings(tree, field);
}

}  // namespace navbench::referee_node
