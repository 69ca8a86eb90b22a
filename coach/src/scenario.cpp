// Loading a scenario: YAML to a parameter tree (common/param_tree.hpp), the tree to the
// declared ScenarioFile (scenario_file.hpp), the file to the checked Scenario
// (scenario_resolver.hpp). Every error is one ScenarioError, and nothing is half-loaded.

#include "navbench/coach/scenario.hpp"

#include <fstream>
#include <sstream>

#include "scenario_file.hpp"
#include "scenario_resolver.hpp"

namespace navbench::coach {

const params::Choices<OthersBehaviour>& othersBehaviourNames() {
  static const params::Choices<OthersBehaviour> names = {{"static", OthersBehaviour::kStatic},
                                                         {"swap", OthersBehaviour::kSwap},
                                                         {"marking", OthersBehaviour::kMarking}};
  return names;
}

const char* othersBehaviourName(OthersBehaviour behaviour) {
  for (const auto& [name, value] : othersBehaviourNames()) {
    if (value == behaviour) return name.c_str();
  }
  return "?";
}

const params::Choices<RefereeCommand>& refereeCommandNames() {
  static const params::Choices<RefereeCommand> names = {{"HALT", RefereeCommand::kHalt},
                                                        {"STOP", RefereeCommand::kStop},
                                                        {"START", RefereeCommand::kStart}};
  return names;
}

const char* refereeCommandName(RefereeCommand command) {
  for (const auto& [name, value] : refereeCommandNames()) {
    if (value == command) return name.c_str();
  }
  return "?";
}

int Scenario::taskCount() const {
  if (marking) return static_cast<int>(marking->waves.size() * marking->defenders.size());
  int count = 0;
  for (const auto& robot : measured) count += static_cast<int>(robot.tasks.size());
  return count;
}

const RobotPlacement* Scenario::placementOf(const RobotKey& robot) const {
  for (const auto& placement : robots) {
    if (placement.robot == robot) return &placement;
  }
  return nullptr;
}

Scenario readScenario(const params::Node& tree, const std::string& source) {
  ScenarioFile file;
  try {
    params::read(file, tree);
  } catch (const params::Error& error) {
    // a tree built in code says nowhere where it came from
    throw ScenarioError(tree.where.empty() ? source + ": " + error.what() : error.what());
  }
  return ScenarioResolver(file, tree, source).resolve();
}

namespace {

params::Node treeOf(const std::string& text, const std::string& source) {
  try {
    return params::parseYaml(text, source);
  } catch (const params::Error& error) {
    throw ScenarioError(error.what());
  }
}

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

Scenario parseScenario(const std::string& text, const std::string& source) {
  return readScenario(treeOf(text, source), source);
}

Scenario loadScenario(const std::string& path) { return parseScenario(fileText(path), path); }

Scenario loadScenario(const std::string& path, const params::Node& overrides) {
  params::Node tree = treeOf(fileText(path), path);
  params::merge(tree, overrides);
  return readScenario(tree, path);
}

std::string scenarioFieldsYaml() { return params::defaultsYaml(ScenarioFile{}); }

}  // namespace navbench::coach
