#include "navbench/common/types.hpp"

#include <cmath>
#include <stdexcept>

namespace navbench {

Team parseTeam(const std::string& name) {
  if (name == "blue") return Team::kBlue;
  if (name == "yellow") return Team::kYellow;
  throw std::invalid_argument("unknown team '" + name + "' (expected blue or yellow)");
}

double wrapAngle(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * M_PI);
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

}  // namespace navbench
