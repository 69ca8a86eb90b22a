#include "navbench/planner/strategy_file.hpp"

#include <algorithm>
#include <vector>

#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {
namespace {

std::string where(const params::Node& node) { return node.where.empty() ? "" : node.where + ": "; }

}  // namespace

params::Node strategySection(const params::Node& file, const std::string& strategy) {
  if (file.isNull()) return file;
  if (!file.isMap()) {
    throw params::Error(where(file) + "expected a map of strategy sections or of parameters, got " +
                        file.describe());
  }
  const std::vector<std::string> names = strategyNames();
  const auto isStrategy = [&names](const std::string& key) {
    return std::find(names.begin(), names.end(), key) != names.end();
  };
  bool sectioned = false;
  for (const auto& [key, value] : file.fields) sectioned = sectioned || isStrategy(key);
  if (!sectioned) return file;
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  for (const auto& [key, value] : file.fields) {
    if (!isStrategy(key)) {
      std::string message = where(value);
      message.append("section '").append(key).append("' is not a strategy name (known: ");
      message.append(known).append(")");
      throw params::Error(message);
    }
  }
  const params::Node* section = file.find(strategy);
  return section != nullptr ? *section : params::Node::makeMap(file.where);
}

}  // namespace navbench::planner
