#pragma once
// Configuration of the simulated world, its robots and its sensor, declared once with the
// parameter mechanism (common/params.hpp, docs/parameters.md): every field's name, unit,
// range and doc below is what `navbench-sim --print-defaults` prints, what --params and
// --set read, what World and VisionModel check, and what the config hash covers. The
// in-class initialisers are the defaults (docs/simulator.md).

#include <array>
#include <cstdint>
#include <string>

#include "navbench/common/field.hpp"
#include "navbench/common/params.hpp"
#include "navbench/common/physical_limits.hpp"

namespace navbench::sim {

/// Limits of the on-board velocity controller (reference.md "Robot limits").
struct RobotLimits {
  double vmax_mps = 3.0;
  double accel_mps2 = 3.0;
  double brake_mps2 = 3.0;
  double omega_max_radps = 10.0;
  double alpha_max_radps2 = 50.0;

  template <class V>
  void declare(V& v) {
    // a robot's physical ceiling (common/physical_limits.hpp): beyond it, refused
    v.number("vmax_mps", vmax_mps, "m/s", robotSpeedRange(), "speed limit");
    v.number("accel_mps2", accel_mps2, "m/s^2", robotAccelRange(),
             "acceleration limit (the speed rises)");
    v.number("brake_mps2", brake_mps2, "m/s^2", robotAccelRange(),
             "braking limit (the velocity change opposes the motion)");
    v.number("omega_max_radps", omega_max_radps, "rad/s", params::above(0.0), "turn rate limit");
    v.number("alpha_max_radps2", alpha_max_radps2, "rad/s^2", params::above(0.0),
             "angular acceleration limit");
  }
};

enum class DriveModel {
  // The commanded velocity is ramped within the limits and tracked by a force on the
  // body: fast, the default for experiments.
  kForceController,
  // Four omni wheels (60/135/225/300 deg) with torque-limited motors; the body motion
  // comes from the summed wheel forces. For realism studies.
  kOmniWheels,
};

/// "force" and "omni", the names --drive and world.drive take.
const params::Choices<DriveModel>& driveModelNames();
/// Parses "force" / "omni"; throws std::invalid_argument naming the bad value.
DriveModel parseDriveModel(const std::string& name);

/// [a, b, c, d] in degrees, for the wheel angles.
const params::Codec<std::array<double, 4>>& fourAnglesCodec();
/// A field by its division letter ("A", "B"): the geometry of common/field.hpp.
const params::Codec<FieldGeometry>& divisionCodec();

/// Omni-wheel drive (DriveModel::kOmniWheels), after grSim's 4-wheel robot.
struct OmniWheelConfig {
  std::array<double, 4> wheel_angles_deg = {60.0, 135.0, 225.0, 300.0};
  double wheel_radius_m = 0.027;
  double wheel_distance_m = 0.078;
  // grSim's 0.2 N*m motor scaled by 2.3 kg / 1.98 kg so the heavier robot keeps its pace
  double motor_stall_torque_nm = 0.23;
  // 200 rad/s is 5.4 m/s at the wheel rim
  double motor_no_load_speed_radps = 200.0;
  double wheel_traction_coefficient = 0.8;

  template <class V>
  void declare(V& v) {
    v.value("wheel_angles_deg", wheel_angles_deg, fourAnglesCodec(),
            "wheel positions around the body, from the front (robot x axis) [deg]");
    v.number("wheel_radius_m", wheel_radius_m, "m", params::above(0.0), "wheel radius");
    v.number("wheel_distance_m", wheel_distance_m, "m", params::above(0.0),
             "body centre to wheel contact point");
    v.number("motor_stall_torque_nm", motor_stall_torque_nm, "N m", params::above(0.0),
             "motor torque at standstill");
    v.number("motor_no_load_speed_radps", motor_no_load_speed_radps, "rad/s", params::above(0.0),
             "wheel speed at which the driving torque has fallen to zero (linear DC motor)");
    v.number("wheel_traction_coefficient", wheel_traction_coefficient, "", params::above(0.0),
             "carpet friction of one wheel: caps its force at mu m g / 4");
  }
};

/// The sensor model (reference.md "ER-Force realism presets"). realismPreset() gives the
/// named presets; --set vision.KEY=VALUE changes one value on top of the preset.
struct RealismConfig {
  // The preset these values started from. A label only, so it is not a declared
  // parameter: the values below are what the sensor uses.
  std::string name = "none";
  double robot_position_sigma_m = 0.0;
  double robot_angle_sigma_rad = 0.0;
  double ball_position_sigma_m = 0.0;
  double robot_missing_probability = 0.0;
  double ball_missing_probability = 0.0;
  double latency_s = 0.035;
  double processing_s = 0.005;

  template <class V>
  void declare(V& v) {
    v.number("robot_position_sigma_m", robot_position_sigma_m, "m", params::atLeast(0.0),
             "Gaussian noise on a robot's x and y");
    v.number("robot_angle_sigma_rad", robot_angle_sigma_rad, "rad", params::atLeast(0.0),
             "Gaussian noise on a robot's heading");
    v.number("ball_position_sigma_m", ball_position_sigma_m, "m", params::atLeast(0.0),
             "Gaussian noise on the ball's x and y");
    v.number("robot_missing_probability", robot_missing_probability, "", params::between(0.0, 1.0),
             "chance that a robot is missing from a frame");
    v.number("ball_missing_probability", ball_missing_probability, "", params::between(0.0, 1.0),
             "chance that the ball is missing from a frame");
    v.number("latency_s", latency_s, "s", params::atLeast(0.0),
             "the true capture happens this long before the frame is sent (sim time)");
    v.number("processing_s", processing_s, "s", params::atLeast(0.0),
             "the frame is stamped capture = sent - processing_s (<= latency_s), hiding "
             "latency_s - processing_s from the receiver");
  }
  /// The stamp may hide latency but never claim a capture after the true one.
  void validate() const;
};

/// "none" or "realistic"; throws std::invalid_argument naming the bad value.
RealismConfig realismPreset(const std::string& name);

struct WorldConfig {
  FieldGeometry field = FieldGeometry::divisionB();
  RobotLimits limits;
  DriveModel drive = DriveModel::kForceController;
  double frame_rate_hz = 60.0;
  int substeps_per_frame = 4;
  double robot_mass_kg = 2.3;
  double ball_mass_kg = 0.046;
  double ball_sliding_decel_mps2 = 3.9;
  double ball_rolling_decel_mps2 = 0.3;
  double ball_roll_threshold_mps = 0.05;
  double max_step_penetration_m = 0.002;
  double actuation_delay_s = 0.030;
  double wall_thickness_m = 0.2;
  double wall_height_m = 0.2;
  double goal_wall_thickness_m = 0.02;
  double max_kick_speed_mps = 6.5;  // SSL rule limit
  double kick_touch_margin_m = 0.01;
  double kick_max_bearing_rad = 0.5235987755982988;  // 30 deg
  double dribble_pull_mps2 = 5.0;
  // Ball contacts are frictionless because the ball's spin is tracked by the carpet
  // model, not by ODE.
  double robot_restitution = 0.2;
  double robot_friction = 0.1;
  double ball_robot_restitution = 0.5;
  double ball_wall_restitution = 0.6;
  OmniWheelConfig omni;
  std::uint64_t seed = 1;

  template <class V>
  void declare(V& v) {
    v.value("division", field, divisionCodec(), "SSL field division, A or B (common/field.hpp)");
    v.section("limits", limits, "the on-board velocity controller's limits");
    v.choice("drive", drive, driveModelNames(),
             "robot model: force (controller) or omni (four torque-limited wheels)");
    declarePhysics(v);
    declareBall(v);
    v.section("omni", omni, "the omni-wheel drive (drive: omni)");
    v.integer("seed", seed, "", params::atLeast(0.0),
              "seed of ODE's solver and, mixed, of the vision noise");
  }
  /// Checks across fields and of the field geometry.
  void validate() const;

 private:
  template <class V>
  void declarePhysics(V& v) {
    v.number("frame_rate_hz", frame_rate_hz, "Hz", params::above(0.0),
             "frames (SIM_TRUTH, VISION) per second of sim time");
    v.integer("substeps_per_frame", substeps_per_frame, "", params::atLeast(1.0),
              "physics steps per frame");
    v.number("robot_mass_kg", robot_mass_kg, "kg", params::above(0.0), "robot mass");
    v.number("max_step_penetration_m", max_step_penetration_m, "m", params::above(0.0),
             "a substep is split when a pair not yet in contact could overlap by more "
             "than this within it (docs/simulator.md, No tunnelling)");
    v.number("actuation_delay_s", actuation_delay_s, "s", params::atLeast(0.0),
             "a command's arrival to its effect on the motors (sim time)");
    v.number("wall_thickness_m", wall_thickness_m, "m", params::above(0.0),
             "boundary walls beyond the run-off area; thick enough that nothing tunnels");
    v.number("wall_height_m", wall_height_m, "m", params::above(0.0),
             "wall and goal height (> the ball radius)");
    v.number("goal_wall_thickness_m", goal_wall_thickness_m, "m", params::above(0.0),
             "goal side and back walls as built; the back wall's collision box is filled "
             "out to the boundary wall behind it");
    v.number("robot_restitution", robot_restitution, "", params::between(0.0, 1.0),
             "restitution of robot-robot and robot-wall contacts");
    v.number("robot_friction", robot_friction, "", params::atLeast(0.0),
             "Coulomb friction of robot contacts");
  }
  template <class V>
  void declareBall(V& v) {
    v.number("ball_mass_kg", ball_mass_kg, "kg", params::above(0.0), "ball mass");
    v.number("ball_sliding_decel_mps2", ball_sliding_decel_mps2, "m/s^2", params::atLeast(0.0),
             "carpet deceleration while the ball slides");
    v.number("ball_rolling_decel_mps2", ball_rolling_decel_mps2, "m/s^2", params::atLeast(0.0),
             "carpet deceleration while the ball rolls");
    v.number("ball_roll_threshold_mps", ball_roll_threshold_mps, "m/s", params::above(0.0),
             "below this slip speed the ball counts as rolling");
    v.number("ball_robot_restitution", ball_robot_restitution, "", params::between(0.0, 1.0),
             "restitution of ball-robot contacts");
    v.number("ball_wall_restitution", ball_wall_restitution, "", params::between(0.0, 1.0),
             "restitution of ball-wall contacts");
    v.number("max_kick_speed_mps", max_kick_speed_mps, "m/s", params::atLeast(0.0),
             "maximum flat kick speed (SSL rule limit 6.5)");
    v.number("kick_touch_margin_m", kick_touch_margin_m, "m", params::atLeast(0.0),
             "the ball counts as at the front within this gap beyond touching");
    v.number("kick_max_bearing_rad", kick_max_bearing_rad, "rad", params::atLeast(0.0),
             "and below this bearing in the robot frame (30 deg)");
    v.number("dribble_pull_mps2", dribble_pull_mps2, "m/s^2", params::atLeast(0.0),
             "dribbler: pull on a ball at the front toward the robot centre (ball accel)");
  }
};

/// Everything navbench-sim configures: `world.*` (physics) and `vision.*` (sensor).
struct SimConfig {
  WorldConfig world;
  RealismConfig vision;

  template <class V>
  void declare(V& v) {
    v.section("world", world, "the physics: field, robots, ball, contacts, actuation delay");
    v.section("vision", vision, "the SSL-Vision-like sensor, on top of the --realism preset");
  }
};

/// The run's configuration: the realism preset first, then `overrides` (the parameter tree
/// of --params, the shorthand options and --set), so an explicit value always wins. Throws
/// std::invalid_argument for an unknown preset, params::Error for a bad override.
SimConfig configureSim(const std::string& realism_preset, const params::Node& overrides);

}  // namespace navbench::sim
