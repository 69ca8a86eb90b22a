#pragma once
// The one registry of navigation strategies: names -> factories and documented defaults
// (docs/adding_a_strategy.md), plus the small helpers every implementation shares to read
// its YAML parameters and to check its input.
//
// A strategy's parameters are a plain struct with in-class defaults that lists its fields
// once, with units and a doc string:
//
//   struct MyParams {
//     double gain_per_s = 2.0;
//     template <class F> void forEachParam(F&& f) {
//       f("gain_per_s", gain_per_s, "position gain, 1/s");
//     }
//     void validate(const std::string& strategy) const;  // throws std::invalid_argument
//   };
//
// parseParams reads a YAML map into it (unknown keys and ill-typed values throw), and
// paramsYaml prints it, comments included, which is what strategyDefaultsYaml returns.

#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "navbench/planner/strategy.hpp"

namespace navbench::planner {

/// Every registered strategy name, sorted.
std::vector<std::string> strategyNames();

/// A new instance of strategy `name` with `params` (a YAML map; null or an empty map gives
/// the defaults) and its own RNG seeded from `seed`. Throws std::invalid_argument naming the
/// unknown strategy and listing the known ones, or naming an unknown or ill-typed parameter.
std::unique_ptr<NavigationStrategy> makeStrategy(const std::string& name,
                                                 const YAML::Node& params, std::uint64_t seed);

/// The documented defaults of strategy `name` as YAML text (one `key: value  # doc` line per
/// parameter). Throws std::invalid_argument like makeStrategy for an unknown name.
std::string strategyDefaultsYaml(const std::string& name);

/// Throws std::invalid_argument naming the first non-finite field of `input` or invalid limit
/// (the NavigationStrategy::plan contract); `strategy` prefixes the message.
void validatePlanningInput(const PlanningInput& input, const std::string& strategy);

namespace detail {

inline std::string scalarText(const YAML::Node& node) {
  return node.IsScalar() ? node.Scalar() : std::string("<non-scalar>");
}

template <class T>
T readParam(const std::string& strategy, const std::string& key, const YAML::Node& node) {
  const auto fail = [&](const char* what) {
    return std::invalid_argument("strategy '" + strategy + "': parameter '" + key + "' must be " +
                                 what + ", got '" + scalarText(node) + "'");
  };
  if (!node.IsScalar()) throw fail(std::is_same_v<T, bool> ? "true or false" : "a number");
  try {
    if constexpr (std::is_same_v<T, bool>) {
      return node.as<bool>();
    } else if constexpr (std::is_same_v<T, int>) {
      return node.as<int>();
    } else {
      const double value = node.as<double>();
      if (!std::isfinite(value)) throw fail("a finite number");
      return value;
    }
  } catch (const YAML::Exception&) {
    if constexpr (std::is_same_v<T, bool>) throw fail("true or false");
    if constexpr (std::is_same_v<T, int>) throw fail("an integer");
    throw fail("a number");
  }
}

template <class T>
std::string formatParam(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else {
    std::ostringstream out;
    out.precision(15);
    out << value;
    std::string text = out.str();
    // "3.0", not "3": the YAML then shows which parameters are real numbers.
    if (std::is_floating_point_v<T> && text.find_first_of(".en") == std::string::npos) {
      text += ".0";
    }
    return text;
  }
}

}  // namespace detail

/// Reads the YAML map `node` into `params` (whose current values are the defaults). Throws
/// std::invalid_argument for a non-map node, an unknown key (listing the known ones) or an
/// ill-typed or non-finite value, then calls params.validate(strategy).
template <class P>
void parseParams(const std::string& strategy, const YAML::Node& node, P& params) {
  if (node && !node.IsNull()) {
    if (!node.IsMap()) {
      throw std::invalid_argument("strategy '" + strategy +
                                  "': parameters must be a YAML map of key: value");
    }
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      bool known = false;
      std::string known_keys;
      params.forEachParam([&](const char* name, auto& field, const char* /*doc*/) {
        known_keys += (known_keys.empty() ? "" : ", ") + std::string(name);
        if (key != name) return;
        known = true;
        using T = std::decay_t<decltype(field)>;
        field = detail::readParam<T>(strategy, key, entry.second);
      });
      if (!known) {
        throw std::invalid_argument("strategy '" + strategy + "': unknown parameter '" + key +
                                    "' (known: " + known_keys + ")");
      }
    }
  }
  params.validate(strategy);
}

/// `params` as YAML text, one `key: value  # doc` line per parameter.
template <class P>
std::string paramsYaml(P params) {
  std::string text;
  params.forEachParam([&](const char* name, auto& field, const char* doc) {
    text += std::string(name) + ": " + detail::formatParam(field) + "  # " + doc + "\n";
  });
  return text;
}

/// Throws std::invalid_argument "strategy 's': parameter 'key' must be <what>, got <value>"
/// unless `ok`; for the validate() methods of parameter structs.
void requireParam(bool ok, const std::string& strategy, const char* key, const char* what,
                  double value);

}  // namespace navbench::planner
