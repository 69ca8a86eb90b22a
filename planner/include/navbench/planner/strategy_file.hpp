#pragma once
// The strategy parameter file of navbench-planner --params: one section per strategy (so one
// file serves a whole comparison), or one bare section for the chosen strategy.
//
//   tbb:                      # sections...       delay_margin: false   # ...or bare
//     delay_margin: false
//   tbbes:
//     delay_s: 0.07

#include <string>

#include "navbench/common/param_tree.hpp"

namespace navbench::planner {

/// The parameters of `strategy` in `file`: its section when any top-level key is a strategy
/// name (an empty map when it has none), otherwise the whole file. A null file gives a null
/// tree (the defaults). Throws params::Error naming the file and line for a file that is no
/// map, or for a section that is not a strategy name when others are.
params::Node strategySection(const params::Node& file, const std::string& strategy);

}  // namespace navbench::planner
