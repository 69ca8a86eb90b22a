#include "navbench/sim/config.hpp"

#include <cmath>
#include <stdexcept>

namespace navbench::sim {

const params::Choices<DriveModel>& driveModelNames() {
  static const params::Choices<DriveModel> names = {{"force", DriveModel::kForceController},
                                                    {"omni", DriveModel::kOmniWheels}};
  return names;
}

DriveModel parseDriveModel(const std::string& name) {
  for (const auto& [known, model] : driveModelNames()) {
    if (known == name) return model;
  }
  throw std::invalid_argument("unknown drive model '" + name + "' (expected force or omni)");
}

const params::Codec<std::array<double, 4>>& fourAnglesCodec() {
  static const params::Codec<std::array<double, 4>> codec{
      [](const params::Node& node) {
        if (!node.isList() || node.items.size() != 4) {
          throw std::invalid_argument("expected four angles [a, b, c, d], got " + node.describe());
        }
        std::array<double, 4> out{};
        for (std::size_t i = 0; i < 4; ++i) out[i] = params::detail::parseNumber(node.items[i]);
        return out;
      },
      [](const std::array<double, 4>& angles) {
        std::string text = "[";
        for (std::size_t i = 0; i < 4; ++i) {
          text += (i > 0 ? ", " : "") + params::detail::formatNumber(angles[i]);
        }
        return text + "]";
      }};
  return codec;
}

const params::Codec<FieldGeometry>& divisionCodec() {
  static const params::Codec<FieldGeometry> codec{
      [](const params::Node& node) {
        return FieldGeometry::byDivision(params::detail::parseText(node));
      },
      [](const FieldGeometry& field) { return params::detail::formatText(field.division); }};
  return codec;
}

void RealismConfig::validate() const {
  if (processing_s > latency_s) {
    throw std::invalid_argument("processing_s (" + params::detail::formatNumber(processing_s) +
                                " s) must not exceed latency_s (" +
                                params::detail::formatNumber(latency_s) +
                                " s): the stamp would claim a capture after the true one");
  }
}

namespace {

void requirePositive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string("field.") + field + " must be > 0, got " +
                                params::detail::formatNumber(value));
  }
}

}  // namespace

void WorldConfig::validate() const {
  // The geometry comes from the division; a configuration built in code may change it.
  requirePositive(field.length_m, "length_m");
  requirePositive(field.width_m, "width_m");
  requirePositive(field.goal_width_m, "goal_width_m");
  requirePositive(field.goal_depth_m, "goal_depth_m");
  requirePositive(field.robot_radius_m, "robot_radius_m");
  requirePositive(field.robot_height_m, "robot_height_m");
  requirePositive(field.ball_radius_m, "ball_radius_m");
  if (!(std::isfinite(field.boundary_width_m) && field.boundary_width_m >= 0.0)) {
    throw std::invalid_argument("field.boundary_width_m must be >= 0, got " +
                                params::detail::formatNumber(field.boundary_width_m));
  }
  if (field.max_robots_per_team < 1 || field.max_robots_per_team > 64) {
    throw std::invalid_argument("field.max_robots_per_team must be within [1, 64], got " +
                                std::to_string(field.max_robots_per_team));
  }
  if (!(wall_height_m > field.ball_radius_m)) {
    throw std::invalid_argument("wall_height_m must exceed the ball radius (" +
                                params::detail::formatNumber(field.ball_radius_m) + " m), got " +
                                params::detail::formatNumber(wall_height_m));
  }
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
  throw std::invalid_argument("unknown realism preset '" + name + "' (expected none or realistic)");
}

SimConfig configureSim(const std::string& realism_preset, const params::Node& overrides) {
  SimConfig config;
  config.vision = realismPreset(realism_preset);
  params::read(config, overrides);
  return config;
}

}  // namespace navbench::sim
