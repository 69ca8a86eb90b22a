#include "navbench/planner/state_predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"

namespace navbench::planner {
namespace {

const ActuatorModel kModel{{3.0, 3.0, 6.0}, {10.0, 20.0}};

RobotState still() { return RobotState{}; }

TEST(ApplyCommand, AcceleratesAtTheAccelLimit) {
  // 0.05 s at 3 m/s^2 toward 1 m/s: v = 0.15, x = 3 * 0.05^2 / 2 = 0.00375.
  const RobotState s = applyCommand(still(), Vec2(1.0, 0.0), 0.0, 0.05, kModel);
  EXPECT_NEAR(s.velocity_mps.x(), 0.15, 1e-12);
  EXPECT_NEAR(s.position_m.x(), 0.00375, 1e-12);
  EXPECT_NEAR(s.velocity_mps.y(), 0.0, 1e-12);
}

TEST(ApplyCommand, ReversalBrakesThenAccelerates) {
  // From +1 m/s toward -1 m/s: brake at 6 for 1/6 s (x += 1/12), then accelerate at 3 for
  // 1/3 s (x -= 1/6); the command is reached exactly at 0.5 s.
  RobotState s;
  s.velocity_mps = Vec2(1.0, 0.0);
  const RobotState e = applyCommand(s, Vec2(-1.0, 0.0), 0.0, 0.5, kModel);
  EXPECT_NEAR(e.velocity_mps.x(), -1.0, 1e-12);
  EXPECT_NEAR(e.position_m.x(), 1.0 / 12.0 - 1.0 / 6.0, 1e-12);
  // and then it cruises
  const RobotState f = applyCommand(s, Vec2(-1.0, 0.0), 0.0, 0.6, kModel);
  EXPECT_NEAR(f.position_m.x(), 1.0 / 12.0 - 1.0 / 6.0 - 0.1, 1e-12);
}

TEST(ApplyCommand, ClampsTheCommandAndRampsTheYawRate) {
  const RobotState s = applyCommand(still(), Vec2(30.0, 0.0), 50.0, 2.0, kModel);
  EXPECT_NEAR(s.velocity_mps.x(), 3.0, 1e-12);
  EXPECT_NEAR(s.yaw_rate_radps, 10.0, 1e-12);
  // Yaw: ramp 0.5 s at 20 rad/s^2 (2.5 rad), then 1.5 s at 10 rad/s: 17.5 rad, wrapped.
  EXPECT_NEAR(s.heading_rad, wrapAngle(17.5), 1e-9);
}

TEST(PredictState, ReplaysOnlyTheCommandsInTheWindow) {
  // Window [now - 0.082, now): nothing before it, so the robot holds its (zero) velocity for
  // 0.032 s; then the command stamped now - 0.05 acts for 0.05 s. The one stamped at now is
  // not in flight yet.
  const double now = 10.0;
  const std::deque<SentCommand> commands{{now - 0.05, Vec2(1.0, 0.0), 5.0},
                                         {now, Vec2(-3.0, 0.0), -5.0}};
  const RobotState p = predictState(still(), commands, now, 0.082, kModel);
  EXPECT_NEAR(p.velocity_mps.x(), 0.15, 1e-12);
  EXPECT_NEAR(p.position_m.x(), 0.00375, 1e-12);
  // yaw: 0.05 s at 20 rad/s^2 toward 5 rad/s
  EXPECT_NEAR(p.yaw_rate_radps, 1.0, 1e-12);
  EXPECT_NEAR(p.heading_rad, 0.5 * 20.0 * 0.05 * 0.05, 1e-12);
}

TEST(PredictState, TheCommandInForceWhenTheWindowOpensActsFromItsStart) {
  // Moving at 2 m/s, the stop command stamped before the window brakes at 6 m/s^2 for the
  // whole 0.082 s: v = 2 - 0.492, x = 2 * 0.082 - 3 * 0.082^2.
  RobotState s;
  s.velocity_mps = Vec2(0.0, 2.0);
  const std::deque<SentCommand> commands{{9.0, Vec2(0.0, 2.0), 0.0}, {9.5, Vec2::Zero(), 0.0}};
  const RobotState p = predictState(s, commands, 10.0, 0.082, kModel);
  EXPECT_NEAR(p.velocity_mps.y(), 2.0 - 6.0 * 0.082, 1e-12);
  EXPECT_NEAR(p.position_m.y(), 2.0 * 0.082 - 3.0 * 0.082 * 0.082, 1e-12);
}

TEST(PredictState, ZeroDelayIsTheIdentityAndBadDelayThrows) {
  RobotState s;
  s.position_m = Vec2(1, 2);
  s.velocity_mps = Vec2(0.5, 0);
  const std::deque<SentCommand> commands{{0.99, Vec2(3.0, 0.0), 0.0}};
  const RobotState p = predictState(s, commands, 1.0, 0.0, kModel);
  EXPECT_EQ(p.position_m, s.position_m);
  EXPECT_EQ(p.velocity_mps, s.velocity_mps);
  EXPECT_THROW(predictState(s, commands, 1.0, -0.01, kModel), std::invalid_argument);
  EXPECT_THROW(predictState(s, commands, 1.0, std::nan(""), kModel), std::invalid_argument);
}

// The real simulator: ODE world, force controller, 30 ms actuation delay, and the "none"
// sensor (exact, 35 ms latency). A command stamped at frame k acts from the first 1/240 s
// substep at or after +30 ms, i.e. +33.3 ms = exactly two frames later, and vision at frame k
// shows the world 35 ms ago. So the command-to-vision delay is 0.035 + 2/60 = 0.0683 s, and
// the state the predictor should recover is the truth two frames after now (when the command
// computed now starts to act). The raw vision misses that by 68 ms of motion: at the
// 0.5-2.5 m/s of this test, 3-17 cm. The predictor only misses what the model does not
// know (the finite-difference velocity lags half a frame, the ramp is applied per substep),
// a few millimetres; the bound 0.3 leaves an order of magnitude of headroom over that while
// still failing for any predictor that replays the wrong window or ignores the commands.
// Velocity is the tighter case: vision misses a * 68 ms = 0.2 m/s while accelerating, the
// predictor inherits the finite difference's half-frame lag, a * dt / 2 = 0.025 m/s, and a
// frame of error around each switch of the square wave; measured 0.058 vs 0.229 m/s rms
// (ratio 0.25, deterministic: no noise, fixed seed).
struct Frame {
  double t_s;
  sim::RobotState truth;
  std::optional<RobotState> predicted;
  std::optional<RobotState> seen;
};

// 600 frames of square-wave commands on the simulator: per frame the truth, the finite-
// difference vision state and its Smith prediction.
std::vector<Frame> driveSquareWaves() {
  sim::WorldConfig config;
  sim::World world(config);
  sim::VisionModel vision(sim::realismPreset("none"), 7);
  const RobotKey robot{Team::kBlue, 0};
  EXPECT_EQ(world.placeRobot(robot, Vec2(0.0, 0.0), 0.0), sim::PlaceStatus::kPlaced);
  const double dt = world.frameDurationSeconds();
  const double delay_s = vision.realism().latency_s + 2.0 * dt;
  const ActuatorModel model{
      {config.limits.vmax_mps, config.limits.accel_mps2, config.limits.brake_mps2},
      {config.limits.omega_max_radps, config.limits.alpha_max_radps2}};
  std::vector<Frame> frames;
  std::deque<SentCommand> commands;
  std::optional<sim::RobotDetection> previous;
  for (int k = 0; k < 600; ++k) {
    const double t = world.timeSeconds();
    const sim::WorldState truth = world.state();
    Frame f{t, truth.robots.at(0), std::nullopt, std::nullopt};
    const auto seen = vision.observe(truth);
    if (seen && !seen->robots.empty()) {
      const sim::RobotDetection& d = seen->robots.front();
      if (previous) {
        RobotState observed;
        observed.position_m = d.position_m;
        observed.heading_rad = d.theta_rad;
        observed.velocity_mps = (d.position_m - previous->position_m) / dt;
        observed.yaw_rate_radps = wrapAngle(d.theta_rad - previous->theta_rad) / dt;
        f.seen = observed;
        f.predicted = predictState(observed, commands, t, delay_s, model);
      }
      previous = d;
    }
    // Square waves on both axes and the yaw rate, periods chosen not to line up.
    const Vec2 v(2.5 * (std::sin(2.0 * M_PI * t / 2.6) >= 0.0 ? 1.0 : -1.0),
                 1.5 * (std::sin(2.0 * M_PI * t / 1.9) >= 0.0 ? 1.0 : -1.0));
    const double omega = 4.0 * (std::sin(2.0 * M_PI * t / 1.4) >= 0.0 ? 1.0 : -1.0);
    sim::RobotCommand command;
    command.robot = robot;
    command.velocity_mps = v;
    command.omega_radps = omega;
    EXPECT_EQ(world.submitCommand(command), sim::CommandStatus::kAccepted);
    commands.push_back({t, v, omega});
    while (commands.front().t_s < t - 0.3) commands.pop_front();
    frames.push_back(f);
    world.stepFrame();
  }
  return frames;
}

TEST(PredictState, RecoversTheSimulatedRobotMuchBetterThanDelayedVision) {
  const std::vector<Frame> frames = driveSquareWaves();
  double pred_pos = 0.0, seen_pos = 0.0, pred_vel = 0.0, seen_vel = 0.0;
  double pred_yaw = 0.0, seen_yaw = 0.0;
  int n = 0;
  for (std::size_t k = 60; k + 2 < frames.size(); ++k) {
    if (!frames[k].predicted) continue;
    const sim::RobotState& target = frames[k + 2].truth;
    const RobotState& p = *frames[k].predicted;
    const RobotState& s = *frames[k].seen;
    pred_pos += (p.position_m - target.position_m).squaredNorm();
    seen_pos += (s.position_m - target.position_m).squaredNorm();
    pred_vel += (p.velocity_mps - target.velocity_mps).squaredNorm();
    seen_vel += (s.velocity_mps - target.velocity_mps).squaredNorm();
    pred_yaw += std::pow(wrapAngle(p.heading_rad - target.theta_rad), 2);
    seen_yaw += std::pow(wrapAngle(s.heading_rad - target.theta_rad), 2);
    ++n;
  }
  ASSERT_GT(n, 400);
  const auto rms = [n](double sum) { return std::sqrt(sum / n); };
  RecordProperty("rms_position_predicted_m", std::to_string(rms(pred_pos)));
  RecordProperty("rms_position_vision_m", std::to_string(rms(seen_pos)));
  std::printf(
      "position rms: predicted %.4f m, vision %.4f m; velocity rms: %.4f vs %.4f m/s; "
      "heading rms: %.4f vs %.4f rad\n",
      rms(pred_pos), rms(seen_pos), rms(pred_vel), rms(seen_vel), rms(pred_yaw), rms(seen_yaw));
  EXPECT_GT(rms(seen_pos), 0.05);  // the test is only meaningful if vision is really stale
  EXPECT_LT(rms(pred_pos), 0.3 * rms(seen_pos));
  EXPECT_LT(rms(pred_vel), 0.3 * rms(seen_vel));
  EXPECT_LT(rms(pred_yaw), 0.3 * rms(seen_yaw));
}

}  // namespace
}  // namespace navbench::planner
