#include "navbench/planner/strategies/tbb.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "navbench/planner/collision_checker.hpp"
#include "navbench/planner/state_predictor.hpp"
#include "navbench/planner/strategy_registry.hpp"
#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"

namespace navbench::planner {
namespace {

const MotionLimits kLimits{3.0, 3.0, 3.0};

TbbParams paramsFor(TbbVariant variant) {
  TbbParams p;
  p.variant = variant;
  return p;
}

TEST(ScoreCandidate, AgreesWithCheckTrajectory) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), vel(-1.5, 1.5), rad(0.05, 0.3);
  const TbbParams params;
  const CollisionCheckParams check{params.collision_dt_s, params.hold_end_s, true};
  int collisions = 0;
  for (int i = 0; i < 500; ++i) {
    ObstacleSet obstacles(0.09);
    for (int k = 0; k < 4; ++k) {
      obstacles.add(MovingCircle{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng)), rad(rng)});
    }
    obstacles.add(StaticRectangle{Vec2(pos(rng), pos(rng)), Vec2(2.5, 2.5)});
    const State2D start{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))};
    if (obstacles.distance(start.position_m, 0.0) < 0.0) continue;
    const auto path = TrajectoryPath::through(
        start, {{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))}},
        {Vec2(pos(rng), pos(rng)), Vec2::Zero()}, kLimits);
    const CandidateScore s = scoreCandidate(path, obstacles, params, false);
    const CollisionReport r = checkTrajectory(path, obstacles, check);
    ASSERT_EQ(s.collides, r.collides);
    ASSERT_DOUBLE_EQ(s.min_clearance_m, r.min_clearance_m);
    if (s.collides) {
      ++collisions;
      ASSERT_DOUBLE_EQ(s.first_collision_s, r.first_collision_s);
    } else {
      const double penalty =
          r.min_clearance_m < 0.1 ? 0.3 * (0.1 - r.min_clearance_m) / 0.1 : 0.0;
      ASSERT_NEAR(s.score_s, path.duration() + penalty, 1e-12);
    }
  }
  EXPECT_GT(collisions, 50);  // both branches were exercised
}

TEST(ScoreCandidate, EscapeTimeIsPenalisedNotACollision) {
  ObstacleSet obstacles(0.0);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.5});
  // From the centre at rest straight out to (2, 0): inside until |x| = 0.5, reached at
  // t = sqrt(2 * 0.5 / 3) = 0.577 s (accelerating at 3 m/s^2); checked every 25 ms, the
  // last inside sample is 0.575 s. The first free one, t = 0.6 s, is at x = 1.5 * 0.36 =
  // 0.54: clearance 0.04 m, penalty 0.3 * (0.1 - 0.04) / 0.1 = 0.18 s.
  const auto path = TrajectoryPath::through({Vec2(0, 0), Vec2::Zero()}, {},
                                            {Vec2(2, 0), Vec2::Zero()}, kLimits);
  TbbParams params;
  const CandidateScore s = scoreCandidate(path, obstacles, params, true);
  EXPECT_FALSE(s.collides);
  EXPECT_NEAR(s.time_inside_s, 0.575, 1e-9);
  EXPECT_NEAR(s.score_s, path.duration() + params.inside_penalty * 0.575 + 0.18, 1e-9);
  EXPECT_TRUE(scoreCandidate(path, obstacles, params, false).collides);
}

TEST(NearestFreePosition, FindsThePointJustOutside) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.2});  // inflated 0.29
  Vec2 free;
  ASSERT_TRUE(nearestFreePosition(obstacles, Vec2(0.1, 0.0), 0.0, 2.0, 0.02, free));
  // Straight out along +x to 0.29 + 0.02, on the 1 cm ring grid.
  EXPECT_NEAR(free.x(), 0.31, 0.011);
  EXPECT_NEAR(free.y(), 0.0, 0.02);
  EXPECT_GE(obstacles.distance(free, 0.0), 0.02);
  ASSERT_TRUE(nearestFreePosition(obstacles, Vec2(1.0, 1.0), 0.0, 2.0, 0.02, free));
  EXPECT_EQ(free, Vec2(1.0, 1.0));
  EXPECT_FALSE(nearestFreePosition(obstacles, Vec2(0.0, 0.0), 0.0, 0.1, 0.02, free));
}

TEST(BangBangSampler, FreeSpaceTakesTheDirectTrajectoryAndBoundsOutTheRest) {
  BangBangSampler sampler(paramsFor(TbbVariant::kTbb), 1);
  const State2D start{Vec2(0, 0), Vec2::Zero()};
  const State2D goal{Vec2(3, 1), Vec2::Zero()};
  const SamplerResult r = sampler.plan(start, goal, ObstacleSet(0.09), kLimits);
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.via.empty());
  // reference.md: (0,0) -> (3,1) with vmax = amax = 3 takes 2.05409 s.
  EXPECT_NEAR(r.path.duration(), 2.05409, 1e-4);
  EXPECT_GT(r.candidates, 25);
  EXPECT_EQ(r.checked, 1);  // every other candidate is at least as long as the optimum
}

TEST(BangBangSampler, GoesAroundAnObstacleAndKeepsItsChoice) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(1.5, 0.0), 0.3});
  BangBangSampler sampler(paramsFor(TbbVariant::kTbb), 3);
  const State2D start{Vec2(0, 0), Vec2::Zero()};
  const State2D goal{Vec2(3, 0), Vec2::Zero()};
  const SamplerResult first = sampler.plan(start, goal, obstacles, kLimits);
  ASSERT_TRUE(first.valid);
  EXPECT_FALSE(first.via.empty());
  EXPECT_GE(first.check.min_clearance_m, 0.0);
  EXPECT_GT(first.path.duration(), BangBang2D(start, goal, kLimits).duration());
  // Same situation again: the new samples must beat the kept choice by 0.05 s to replace it,
  // and the score can only improve.
  const SamplerResult second = sampler.plan(start, goal, obstacles, kLimits);
  ASSERT_TRUE(second.valid);
  EXPECT_LE(second.score_s, first.score_s + 1e-12);
  if (!second.kept_previous) {
    EXPECT_LT(second.score_s, first.score_s - 0.05 + 1e-12);
  }
}

TEST(BangBangSampler, MovesABlockedGoalAndEscapesABlockedStart) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(2.0, 0.0), 0.2});
  obstacles.add(StaticCircle{Vec2(0.0, 0.0), 0.2});
  BangBangSampler sampler(paramsFor(TbbVariant::kTbb), 3);
  const SamplerResult r = sampler.plan({Vec2(0.05, 0.0), Vec2::Zero()},
                                       {Vec2(1.95, 0.0), Vec2::Zero()}, obstacles, kLimits);
  EXPECT_TRUE(r.start_escaped);
  EXPECT_TRUE(r.goal_moved);
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.goal.position_m.x(), 2.0 - 0.31, 0.011);
  EXPECT_GE(obstacles.distance(r.path.position(r.path.duration()), 0.0), 0.0);
}

TEST(TbbStrategy, TbbPlansFromVisionAndTbbesFromThePrediction) {
  PlanningInput in;
  in.now_s = 5.0;
  in.vision.position_m = Vec2(0.0, 0.0);
  in.vision.velocity_mps = Vec2(0.5, 0.0);
  in.filtered.position_m = Vec2(0.01, 0.0);
  in.filtered.velocity_mps = Vec2(0.6, 0.0);
  in.recent_commands = {{4.9, Vec2(1.0, 0.0), 0.0}, {4.95, Vec2(1.5, 0.0), 0.0}};
  in.target_position_m = Vec2(2.0, 1.0);
  in.obstacles = ObstacleSet(0.09);

  TbbStrategy tbb(paramsFor(TbbVariant::kTbb), 1);
  const PlanningOutput a = tbb.plan(in);
  EXPECT_EQ(a.planned_from.position_m, in.vision.position_m);
  EXPECT_EQ(a.planned_from.velocity_mps, in.vision.velocity_mps);
  EXPECT_EQ(a.reference_position_m, in.vision.position_m);
  // The command is the plan one cycle ahead.
  EXPECT_EQ(a.command_velocity_mps, tbb.lastResult().path.velocity(in.cycle_dt_s));
  EXPECT_DOUBLE_EQ(a.estimated_time_to_goal_s, tbb.lastResult().path.duration());

  TbbStrategy tbbes(paramsFor(TbbVariant::kTbbes), 1);
  const PlanningOutput b = tbbes.plan(in);
  const RobotState predicted =
      predictState(in.filtered, in.recent_commands, in.now_s, 0.082, {in.limits, in.angular});
  EXPECT_EQ(b.planned_from.position_m, predicted.position_m);
  EXPECT_EQ(b.planned_from.velocity_mps, predicted.velocity_mps);
  // Replayed: 0.032 s of the command stamped 4.9 (ramp 0.6 -> 0.696 m/s at 3 m/s^2), then
  // 0.05 s of the one stamped 4.95 (-> 0.846 m/s).
  EXPECT_NEAR(predicted.velocity_mps.x(), 0.846, 1e-12);
}

TEST(TbbStrategy, FeedbackCorrectsTheErrorToTheTrackedReference) {
  TbbParams p = paramsFor(TbbVariant::kTbbesFb);
  p.delay_s = 0.0;  // predicted = filtered, so the test controls the measured state exactly
  TbbStrategy fb(p, 1);
  PlanningInput in;
  in.now_s = 1.0;
  in.target_position_m = Vec2(2.0, 0.0);
  in.obstacles = ObstacleSet(0.09);
  fb.plan(in);
  const TrajectoryPath first = fb.lastResult().path;

  // One cycle later the robot is 4 cm to the side of where the plan says it should be.
  in.now_s += in.cycle_dt_s;
  const TrajectoryPoint ref = first.at(in.cycle_dt_s);
  in.filtered.position_m = ref.position_m + Vec2(0.0, 0.04);
  in.filtered.velocity_mps = ref.velocity_mps;
  const PlanningOutput out = fb.plan(in);
  EXPECT_TRUE(out.planned_from.position_m.isApprox(ref.position_m, 1e-12));
  EXPECT_TRUE(out.reference_position_m.isApprox(ref.position_m, 1e-12));
  const Vec2 feedback = out.command_velocity_mps - fb.lastResult().path.velocity(in.cycle_dt_s);
  EXPECT_NEAR(feedback.x(), 0.0, 1e-9);
  EXPECT_NEAR(feedback.y(), -2.0 * 0.04, 1e-9);  // position_gain_per_s * error

  // Far off (beyond resync_position_error_m): re-plan from the measured state, no feedback.
  in.now_s += in.cycle_dt_s;
  in.filtered.position_m = Vec2(0.5, 0.5);
  const PlanningOutput resync = fb.plan(in);
  EXPECT_EQ(resync.planned_from.position_m, Vec2(0.5, 0.5));
  EXPECT_EQ(resync.command_velocity_mps, fb.lastResult().path.velocity(in.cycle_dt_s));
}

// Closed loop on the real simulator (ODE, force controller, 30 ms actuation delay, 35 ms
// vision latency, no noise). The robot drives 2.5 m to rest. The thesis's finding, much
// amplified here: TBB plans from the stale vision state and commands the planned velocity
// one cycle ahead of it. The robot's controller ramps from its *true* velocity toward that
// command, which is only a*dt above the velocity seen 68 ms ago, so the robot speeds up and
// brakes at about a/6 and overshoots by metres (it has not settled after 20 s). TBBES, with
// the delay matched to this simulator (0.035 + 2/60 s), plans from where the robot will be
// and stops on the goal; TBBES-FB likewise.
struct SimRun {
  double overshoot_m = 0.0;
  double final_error_m = 0.0;
  double final_speed_mps = 0.0;
};

SimRun driveInSimulator(const std::string& strategy_name, const YAML::Node& params,
                        int frames = 300) {
  sim::WorldConfig config;
  sim::World world(config);
  sim::VisionModel vision(sim::realismPreset("none"), 3);
  const RobotKey robot{Team::kBlue, 0};
  world.placeRobot(robot, Vec2(-1.25, 0.0), 0.0);
  auto strategy = makeStrategy(strategy_name, params, 1);
  const Vec2 goal(1.25, 0.0);
  std::deque<SentCommand> commands;
  std::optional<sim::RobotDetection> previous;
  SimRun run;
  const double dt = world.frameDurationSeconds();
  for (int k = 0; k < frames; ++k) {
    const double t = world.timeSeconds();
    const sim::WorldState truth = world.state();
    run.overshoot_m = std::max(run.overshoot_m, truth.robots.at(0).position_m.x() - goal.x());
    const auto frame = vision.observe(truth);
    if (frame && !frame->robots.empty()) {
      const sim::RobotDetection d = frame->robots.front();
      if (previous) {
        PlanningInput in;
        in.now_s = t;
        in.cycle_dt_s = dt;
        in.vision.position_m = d.position_m;
        in.vision.heading_rad = d.theta_rad;
        in.vision.velocity_mps = (d.position_m - previous->position_m) / dt;
        in.filtered = in.vision;
        in.recent_commands = commands;
        in.target_position_m = goal;
        in.obstacles = ObstacleSet(0.09);
        const PlanningOutput out = strategy->plan(in);
        if (std::getenv("NAVBENCH_TRACE")) {
          std::printf("%s t=%.3f true x=%.3f vx=%.3f vis x=%.3f vx=%.3f cmd=%.3f,%.3f T=%.3f\n",
                      strategy_name.c_str(), t, truth.robots.at(0).position_m.x(),
                      truth.robots.at(0).velocity_mps.x(), in.vision.position_m.x(),
                      in.vision.velocity_mps.x(), out.command_velocity_mps.x(),
                      out.command_velocity_mps.y(), out.estimated_time_to_goal_s);
        }
        sim::RobotCommand c;
        c.robot = robot;
        c.velocity_mps = out.command_velocity_mps;
        c.omega_radps = out.command_omega_radps;
        world.submitCommand(c);
        commands.push_back({t, out.command_velocity_mps, out.command_omega_radps});
        while (commands.front().t_s < t - 0.3) commands.pop_front();
      }
      previous = d;
    }
    world.stepFrame();
  }
  const sim::RobotState end = world.state().robots.at(0);
  run.final_error_m = (end.position_m - goal).norm();
  run.final_speed_mps = end.velocity_mps.norm();
  return run;
}

TEST(TbbStrategy, InTheSimulatorTbbesOvershootsLessThanTbb) {
  YAML::Node matched;
  matched["delay_s"] = 0.035 + 2.0 / 60.0;
  const SimRun tbb = driveInSimulator("tbb", YAML::Node());
  const SimRun tbbes = driveInSimulator("tbbes", matched);
  const SimRun fb = driveInSimulator("tbbes_fb", matched);
  // The thesis's 0.082 s over-predicts this simulator by 14 ms; it must still work.
  const SimRun tbbes_default = driveInSimulator("tbbes", YAML::Node());
  const SimRun fb_default = driveInSimulator("tbbes_fb", YAML::Node());
  std::printf("default delay: tbbes overshoot %.4f m error %.4f m, tbbes_fb %.4f m / %.4f m\n",
              tbbes_default.overshoot_m, tbbes_default.final_error_m, fb_default.overshoot_m,
              fb_default.final_error_m);
  std::printf("overshoot: tbb %.4f m, tbbes %.4f m, tbbes_fb %.4f m; final error %.4f / %.4f / "
              "%.4f m\n",
              tbb.overshoot_m, tbbes.overshoot_m, fb.overshoot_m, tbb.final_error_m,
              tbbes.final_error_m, fb.final_error_m);
  for (const SimRun& r : {tbbes, fb, tbbes_default, fb_default}) {
    EXPECT_LT(r.final_error_m, 0.03);
    EXPECT_LT(r.final_speed_mps, 0.1);
    EXPECT_LT(r.overshoot_m, 0.1);
  }
  // Plain TBB (the vision state as the current one) settles with its default look-ahead but
  // overshoots clearly more than the estimator variants at the thesis's delay...
  EXPECT_LT(tbb.final_error_m, 0.03);
  EXPECT_GT(tbb.overshoot_m, 0.05);
  EXPECT_GT(tbb.overshoot_m, 5.0 * (tbbes_default.overshoot_m + 0.001));
  // ...and commanding only one cycle ahead of the stale state does not settle at all
  // (docs/strategies.md, "TBB and the delay").
  YAML::Node one_cycle;
  one_cycle["command_lookahead_cycles"] = 1.0;
  EXPECT_GT(driveInSimulator("tbb", one_cycle).overshoot_m, 0.5);
}

}  // namespace
}  // namespace navbench::planner
