#pragma once
// Configuration of the simulated world, its robots and its sensor. Defaults are the
// documented ones (docs/simulator.md); every field carries its unit in its name.

#include <array>
#include <cstdint>
#include <string>

#include "navbench/common/field.hpp"

namespace navbench::sim {

// Limits of the on-board velocity controller (reference.md "Robot limits").
struct RobotLimits {
  double vmax_mps = 3.0;
  double accel_mps2 = 3.0;
  double brake_mps2 = 3.0;
  double omega_max_radps = 10.0;
  double alpha_max_radps2 = 50.0;
};

enum class DriveModel {
  // The commanded velocity is ramped within the limits and tracked by a force on the
  // body: fast, the default for experiments.
  kForceController,
  // Four omni wheels (60/135/225/300 deg) with torque-limited motors; the body motion
  // comes from the summed wheel forces. For realism studies.
  kOmniWheels,
};

// Omni-wheel drive (DriveModel::kOmniWheels), after grSim's 4-wheel robot.
struct OmniWheelConfig {
  // wheel positions around the body, measured from the front (robot x axis), deg
  std::array<double, 4> wheel_angles_deg = {60.0, 135.0, 225.0, 300.0};
  double wheel_radius_m = 0.027;
  // body centre to wheel contact point, m
  double wheel_distance_m = 0.078;
  // grSim's 0.2 N*m motor scaled by 2.3 kg / 1.98 kg so the heavier robot keeps its pace
  double motor_stall_torque_nm = 0.23;
  // wheel speed at which the motor torque has fallen to zero (linear DC-motor curve),
  // rad/s; 200 rad/s is 5.4 m/s at the wheel rim
  double motor_no_load_speed_radps = 200.0;
  // carpet friction of one wheel; caps its force at mu * m * g / 4
  double wheel_traction_coefficient = 0.8;
};

// Parses "force" / "omni"; throws std::invalid_argument naming the bad value.
DriveModel parseDriveModel(const std::string& name);

// Sensor model (reference.md "ER-Force realism presets").
struct RealismConfig {
  std::string name = "none";
  double robot_position_sigma_m = 0.0;
  double robot_angle_sigma_rad = 0.0;
  double ball_position_sigma_m = 0.0;
  double robot_missing_probability = 0.0;
  double ball_missing_probability = 0.0;
  // true capture happens latency_s before the frame is sent
  double latency_s = 0.035;
  // the frame is stamped capture = sent - processing_s, hiding latency_s - processing_s
  double processing_s = 0.005;
};

// "none" or "realistic"; throws std::invalid_argument naming the bad value.
RealismConfig realismPreset(const std::string& name);

struct WorldConfig {
  FieldGeometry field = FieldGeometry::divisionB();
  RobotLimits limits;
  DriveModel drive = DriveModel::kForceController;
  double frame_rate_hz = 60.0;
  int substeps_per_frame = 4;
  double robot_mass_kg = 2.3;
  double ball_mass_kg = 0.046;
  // ball deceleration while sliding / rolling on the carpet, m/s^2
  double ball_sliding_decel_mps2 = 3.9;
  double ball_rolling_decel_mps2 = 0.3;
  // below this slip speed the ball counts as rolling, m/s
  double ball_roll_threshold_mps = 0.05;
  // a substep is split when some pair not yet in contact could overlap by more than this
  // within it (fast ball or robots about to hit), m; see docs/simulator.md
  double max_step_penetration_m = 0.002;
  // delay from a command's arrival to its effect on the motors, s (sim time)
  double actuation_delay_s = 0.030;
  // wall thickness beyond the run-off area, m; thick enough that nothing tunnels
  double wall_thickness_m = 0.2;
  double wall_height_m = 0.2;
  // goal side and back walls as built; the back wall's collision box is filled out to the
  // boundary wall behind it so a fast ball cannot tunnel through it, m
  double goal_wall_thickness_m = 0.02;
  // maximum flat kick speed, m/s (SSL rule limit 6.5)
  double max_kick_speed_mps = 6.5;
  // the ball counts as "at the front" within this gap beyond touching and this bearing, m, rad
  double kick_touch_margin_m = 0.01;
  double kick_max_bearing_rad = 0.5235987755982988;  // 30 deg
  // dribbler: pull on a ball touching the front toward the robot centre, m/s^2 of ball accel
  double dribble_pull_mps2 = 5.0;
  // contact coefficients (restitution 0..1, Coulomb friction); ball contacts are frictionless
  // because the ball's spin is tracked by the carpet model, not by ODE
  double robot_restitution = 0.2;
  double robot_friction = 0.1;
  double ball_robot_restitution = 0.5;
  double ball_wall_restitution = 0.6;
  OmniWheelConfig omni;
  std::uint64_t seed = 1;
};

}  // namespace navbench::sim
