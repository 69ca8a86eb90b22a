#pragma once
// Everything navbench-referee is configured with: the referee (rules on/off, their
// thresholds, the keeper exemption, the reducer) and the vision filter, declared once
// (docs/parameters.md). Every key is optional (the in-class defaults apply); an unknown key
// or a bad value throws params::Error naming the file, the line and the key. Format and
// keys: docs/referee.md, or `navbench-referee --print-defaults`.

#include "navbench/common/field.hpp"
#include "navbench/common/param_tree.hpp"
#include "navbench/common/params.hpp"
#include "navbench/referee/referee.hpp"
#include "navbench/referee/vision_filter.hpp"

namespace navbench::referee {

struct RefereeSettings {
  RefereeConfig referee;
  VisionFilterConfig vision_filter;

  template <class V>
  void declare(V& v) {
    referee.declare(v);  // the referee's keys sit at the top of the file
    v.section("vision_filter", vision_filter,
              "the referee's own tracker for --input vision (docs/referee.md, \"Truth and "
              "vision input\")");
  }
};

// Reads a parameter tree (a --params file with its --set overrides; a null tree gives the
// defaults). `field` comes from the command line (the division), not from the tree.
// Throws params::Error ("FILE:LINE: KEY: WHAT").
RefereeSettings readRefereeSettings(const params::Node& tree,
                                    const FieldGeometry& field = FieldGeometry{});

}  // namespace navbench::referee
