#include "navbench/sim/config.hpp"

#include <stdexcept>

namespace navbench::sim {

DriveModel parseDriveModel(const std::string& name) {
  if (name == "force") return DriveModel::kForceController;
  if (name == "omni") return DriveModel::kOmniWheels;
  throw std::invalid_argument("unknown drive model '" + name + "' (expected force or omni)");
}

RealismConfig realismPreset(const std::string& name) {
  RealismConfig realism;  // the in-class defaults are the "none" preset
  if (name == "none") return realism;
  if (name == "realistic") {
    realism.name = "realistic";
    realism.robot_position_sigma_m = 0.0013;
    realism.robot_angle_sigma_rad = 0.01;
    realism.ball_position_sigma_m = 0.0014;
    realism.robot_missing_probability = 0.02;
    realism.ball_missing_probability = 0.05;
    realism.latency_s = 0.035;
    realism.processing_s = 0.010;
    return realism;
  }
  throw std::invalid_argument("unknown realism preset '" + name +
                              "' (expected none or realistic)");
}

}  // namespace navbench::sim
