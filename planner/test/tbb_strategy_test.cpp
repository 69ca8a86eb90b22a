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

TEST(DelayMargin, StoppingExcessIsTheReactionDistancePlusTheBrakingShortfall) {
  // 2 m/s, 0.082 s late, then 0.4 of 3 m/s^2: 0.164 m + 4 / 2 * (2.5 - 1) / 3 = 1.164 m.
  EXPECT_NEAR(delayStoppingExcess(2.0, 0.082, 0.4, 3.0), 1.164, 1e-12);
  // Full braking leaves only the reaction distance; rest or moving away adds nothing.
  EXPECT_NEAR(delayStoppingExcess(2.0, 0.082, 1.0, 3.0), 0.164, 1e-12);
  EXPECT_EQ(delayStoppingExcess(0.0, 0.082, 0.4, 3.0), 0.0);
  EXPECT_EQ(delayStoppingExcess(-1.0, 0.082, 0.4, 3.0), 0.0);
}

TEST(DelayMargin, GrowsEachStaticRectangleByTheSpeedClosingOnIt) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
  obstacles.add(StaticCircle{Vec2(0.0, 2.0), 0.2});
  TbbParams p = paramsFor(TbbVariant::kTbb);  // 0.082 s, 0.4
  const Vec2 at(2.0, 0.0);
  const auto distance = [&](const Vec2& v) {
    return withDelayMargin(obstacles, {at, v}, p, kLimits).rectangles().at(0).distance(at);
  };
  // Head-on at 2 m/s: 1.5 m to the box, less the robot radius and the 1.164 m excess.
  EXPECT_NEAR(distance(Vec2(2.0, 0.0)), 1.5 - 0.09 - 1.164, 1e-12);
  // Diagonal (1, 1): only the 1 m/s toward the box counts, 0.082 + 1.5 / 6 = 0.332 m.
  EXPECT_NEAR(distance(Vec2(1.0, 1.0)), 1.5 - 0.09 - 0.332, 1e-12);
  // Along the box's face or away from it: unchanged.
  EXPECT_NEAR(distance(Vec2(0.0, 2.0)), 1.5 - 0.09, 1e-12);
  EXPECT_NEAR(distance(Vec2(-2.0, 0.0)), 1.5 - 0.09, 1e-12);
  // Circles (robots, the ball) are not static walls: unchanged, whatever the speed.
  const ObstacleSet grown = withDelayMargin(obstacles, {at, Vec2(0.0, 3.0)}, p, kLimits);
  ASSERT_EQ(grown.circles().size(), 1u);
  EXPECT_NEAR(grown.distance(Vec2(0.0, 1.0), 0.0), 1.0 - 0.29, 1e-12);
}

// A target 0.3 m in front of a defense area (the e2e test's closest), approached head-on.
struct AreaApproach {
  ObstacleSet obstacles{0.09};
  PlanningInput in;
  AreaApproach(const Vec2& vision_velocity) {
    obstacles.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
    in.vision.position_m = Vec2(1.7, 0.0);
    in.vision.velocity_mps = vision_velocity;
    in.filtered = in.vision;
    in.target_position_m = Vec2(3.2, 0.0);
    in.obstacles = obstacles;
  }
};

TEST(DelayMargin, AtSpeedTbbBrakesForAPointShortOfTheAreaAtRestItReachesTheTarget) {
  const auto tbb = makeStrategy("tbb", YAML::Node(), 1);
  // At 3 m/s toward the area the excess is 0.246 + 4.5 * 1.5 / 3 = 2.496 m, more than the
  // 1.71 m left to the inflated area: braking this late, the loop would stop inside it. The
  // start counts as inside the grown area, the goal moves to where the grown area leaves
  // room (x = 3.5 - 0.09 - 2.496 - 0.02), and the plan brakes, never entering the real area.
  AreaApproach fast(Vec2(3.0, 0.0));
  const PlanningOutput a = tbb->plan(fast.in);
  EXPECT_TRUE(a.start_escaped);
  EXPECT_TRUE(a.goal_moved);
  EXPECT_LT(a.samples.back().position_m.x(), 3.5 - 0.09 - 2.496 + 0.03);
  for (const TrajectoryPoint& s : a.samples) {
    EXPECT_GE(fast.obstacles.distance(s.position_m, s.t_s), 0.0);
  }
  // The same start at rest: nothing closes on the area, the plan ends on the target.
  tbb->reset();
  AreaApproach still(Vec2::Zero());
  const PlanningOutput b = tbb->plan(still.in);
  EXPECT_FALSE(b.goal_moved);
  EXPECT_NEAR((b.samples.back().position_m - still.in.target_position_m).norm(), 0.0, 1e-9);
  // With the margin switched off, the fast start plans straight to the target.
  YAML::Node off;
  off["delay_margin"] = false;
  const auto plain = makeStrategy("tbb", off, 1);
  const PlanningOutput c = plain->plan(fast.in);
  EXPECT_FALSE(c.goal_moved);
  EXPECT_NEAR((c.samples.back().position_m - fast.in.target_position_m).norm(), 0.0, 1e-9);
}

TEST(DelayMargin, TheEstimatorVariantsHaveNone) {
  for (const char* name : {"tbbes", "tbbes_fb"}) {
    YAML::Node p;
    p["delay_margin"] = true;
    EXPECT_THROW(makeStrategy(name, p, 1), std::invalid_argument) << name;
  }
  AreaApproach fast(Vec2(3.0, 0.0));
  const auto tbbes = makeStrategy("tbbes", YAML::Node(), 1);
  EXPECT_FALSE(tbbes->plan(fast.in).goal_moved);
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

// Closed loop on the simulator with the realistic vision (35 ms latency, 1.3 mm noise, 2 %
// missing detections) and its 30 ms actuation delay: plain TBB drives 3.9 m head-on at a
// target 3 cm outside the inflated defense area, the hardest case the delay margin has to
// keep reachable. Reports whether the robot's body ever touched the area and when it first
// met the node's Finish condition (0.03 m, 0.2 m/s).
struct AreaRun {
  double deepest_m = -1.0;  ///< largest signed distance of the body into the area, m
  double finished_s = -1.0;  ///< -1: never
};

AreaRun driveAtTheArea(const YAML::Node& params, std::uint64_t seed) {
  sim::World world{sim::WorldConfig{}};
  sim::VisionModel vision(sim::realismPreset("realistic"), seed);
  const RobotKey robot{Team::kBlue, 0};
  world.placeRobot(robot, Vec2(-0.5, 0.3), 0.0);
  const StaticRectangle area{Vec2(3.5, -1.0), Vec2(4.5, 1.0)};
  const Vec2 goal(3.5 - 0.09 - 0.03, 0.3);
  auto strategy = makeStrategy("tbb", params, 1);
  std::optional<sim::RobotDetection> previous;
  double previous_t = 0.0;
  AreaRun run;
  for (int k = 0; k < 720; ++k) {
    const double t = world.timeSeconds();
    const sim::RobotState truth = world.state().robots.at(0);
    run.deepest_m = std::max(run.deepest_m, 0.09 - area.distance(truth.position_m));
    if (run.finished_s < 0.0 && (truth.position_m - goal).norm() < 0.03 &&
        truth.velocity_mps.norm() < 0.2) {
      run.finished_s = t;
    }
    const auto frame = vision.observe(world.state());
    if (frame && !frame->robots.empty()) {
      const sim::RobotDetection d = frame->robots.front();
      if (previous) {
        PlanningInput in;
        in.now_s = t;
        in.cycle_dt_s = world.frameDurationSeconds();
        in.vision.position_m = d.position_m;
        in.vision.heading_rad = d.theta_rad;
        in.vision.velocity_mps = (d.position_m - previous->position_m) / (t - previous_t);
        in.filtered = in.vision;
        in.target_position_m = goal;
        in.obstacles = ObstacleSet(0.09);
        in.obstacles.add(area);
        const PlanningOutput out = strategy->plan(in);
        sim::RobotCommand c;
        c.robot = robot;
        c.velocity_mps = out.command_velocity_mps;
        c.omega_radps = out.command_omega_radps;
        world.submitCommand(c);
      }
      previous = d;
      previous_t = t;
    }
    world.stepFrame();
  }
  return run;
}

TEST(DelayMargin, InTheSimulatorTbbReachesATargetNextToTheAreaWithoutTouchingIt) {
  YAML::Node off;
  off["delay_margin"] = false;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const AreaRun with = driveAtTheArea(YAML::Node(), seed);
    const AreaRun without = driveAtTheArea(off, seed);
    std::printf("seed %llu: deepest %.3f m, finished at %.2f s; without the margin %.3f m, %.2f s\n",
                static_cast<unsigned long long>(seed), with.deepest_m, with.finished_s,
                without.deepest_m, without.finished_s);
    // With the margin it brakes early enough, never touches, and finishes in one approach.
    EXPECT_LT(with.deepest_m, 0.0) << seed;
    EXPECT_GT(with.finished_s, 0.0) << seed;
    EXPECT_LT(with.finished_s, 5.0) << seed;
    // Without it the late, weak braking carries the body well into the area.
    EXPECT_GT(without.deepest_m, 0.3) << seed;
  }
}

}  // namespace
}  // namespace navbench::planner
