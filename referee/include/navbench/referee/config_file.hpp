#pragma once
// The referee's YAML config: rules on/off, their thresholds, the keeper exemption, the
// reducer and the vision filter. Every key is optional (the in-class defaults apply); an
// unknown key or a bad value throws, naming it and the file. Format: docs/referee.md.

#include <string>

#include "navbench/common/field.hpp"
#include "navbench/referee/referee.hpp"
#include "navbench/referee/vision_filter.hpp"

namespace navbench::referee {

struct RefereeSettings {
  RefereeConfig referee;
  VisionFilterConfig vision_filter;
};

// Parses YAML text; `where` names its origin in error messages. `field` comes from the
// command line (the division), not from the file. Throws std::invalid_argument.
RefereeSettings parseRefereeSettings(const std::string& yaml_text, const std::string& where,
                                     const FieldGeometry& field = FieldGeometry{});

// Reads and parses a file; throws std::invalid_argument if it cannot be read or parsed.
RefereeSettings loadRefereeSettings(const std::string& path,
                                    const FieldGeometry& field = FieldGeometry{});

}  // namespace navbench::referee
