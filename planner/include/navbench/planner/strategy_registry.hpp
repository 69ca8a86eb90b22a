#pragma once
// The one registry of navigation strategies: names -> a declared parameter struct and a
// factory (docs/adding_a_strategy.md). Each strategy's parameters are declared once
// (common/params.hpp), so reading them, their documented defaults and their config hash all
// come from that declaration.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "navbench/common/param_tree.hpp"
#include "navbench/common/params.hpp"
#include "navbench/planner/clock.hpp"
#include "navbench/planner/strategy.hpp"

namespace navbench::planner {

/// Every registered strategy name, sorted.
std::vector<std::string> strategyNames();

/// A new instance of strategy `name` with `params` (a map of its parameters; a null tree or
/// an empty map gives the defaults), its own RNG seeded from `seed`, and `clock` for the
/// strategies that cap their search in wall-clock time (empty: no cap). Throws
/// std::invalid_argument naming the unknown strategy and listing the known ones, or
/// params::Error ("strategy 'NAME': WHERE: KEY: WHAT") for an unknown, ill-typed or
/// out-of-range parameter.
std::unique_ptr<NavigationStrategy> makeStrategy(const std::string& name,
                                                 const params::Node& params, std::uint64_t seed,
                                                 const MonotonicClock& clock = {});

/// The documented parameters of strategy `name` with the values `params` gives them over
/// the defaults (params::defaultsYaml: one `key: value  # doc [unit] (range)` line per
/// parameter). Throws like makeStrategy, so a value out of range fails here.
std::string strategyDefaultsYaml(const std::string& name, const params::Node& params = {});

/// Every parameter of strategy `name` with the value `params` gives it, in declaration order
/// (params::describe): for the config hash and for docs. Throws like makeStrategy.
std::vector<params::FieldInfo> strategyParameters(const std::string& name,
                                                  const params::Node& params);

}  // namespace navbench::planner
