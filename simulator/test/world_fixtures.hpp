#pragma once
// Shared helpers of the simulator's world tests.

#include <stdexcept>

#include "navbench/sim/world.hpp"

namespace navbench::sim::test_helpers {

inline constexpr double kTol = 1e-9;

inline const RobotKey kBlue0{Team::kBlue, 0};
inline const RobotKey kBlue1{Team::kBlue, 1};

inline WorldConfig noDelayConfig() {
  WorldConfig config;
  config.actuation_delay_s = 0.0;
  return config;
}

inline RobotCommand velocityCommand(const RobotKey& robot, const Vec2& velocity_mps,
                                    double omega_radps = 0.0,
                                    CommandFrame frame = CommandFrame::kField) {
  RobotCommand c;
  c.robot = robot;
  c.frame = frame;
  c.velocity_mps = velocity_mps;
  c.omega_radps = omega_radps;
  return c;
}

inline const RobotState& robotIn(const WorldState& state, const RobotKey& key) {
  for (const RobotState& r : state.robots) {
    if (r.robot == key) return r;
  }
  throw std::runtime_error("robot missing from state");
}

}  // namespace navbench::sim::test_helpers
