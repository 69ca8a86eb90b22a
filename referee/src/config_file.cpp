#include "navbench/referee/config_file.hpp"

namespace navbench::referee {

RefereeSettings readRefereeSettings(const params::Node& tree, const FieldGeometry& field) {
  RefereeSettings settings;
  settings.referee.field = field;
  params::read(settings, tree);
  return settings;
}

}  // namespace navbench::referee
