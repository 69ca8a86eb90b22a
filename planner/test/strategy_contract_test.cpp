// The contract every registered strategy must meet (docs/adding_a_strategy.md). Runs for each
// name strategyNames() returns, so a new strategy is tested by registering it.
//
// The closed loop here is a simple kinematic robot with the delays of navbench-sim's loop:
// vision shows the state of kVisionDelayCycles ago (and the filter the same), and a command
// takes effect kActuationDelayCycles after it was sent, through applyCommand (the
// accel-limited ramp of navbench-sim's controller). Together they are the thesis's 0.082 s
// command-to-vision delay that the strategies' defaults are set for (TBBES's delay_s,
// TBB's command look-ahead). Finer timing is tested elsewhere (state_predictor_test,
// tbb_simulator_test); this is about correctness in the loop the strategies are made for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "navbench/planner/state_predictor.hpp"
#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {
namespace {

constexpr double kDt = 1.0 / 60.0;
// 35 ms of vision latency, and 30 ms of actuation plus the one frame a command waits in
// lockstep: 5 cycles, 0.083 s.
constexpr std::size_t kVisionDelayCycles = 2;
constexpr std::size_t kActuationDelayCycles = 3;
constexpr double kRobotRadius = 0.09;
const MotionLimits kLimits{3.0, 3.0, 3.0};
const AngularLimits kAngular{10.0, 20.0};

ObstacleSet emptySet() { return ObstacleSet(kRobotRadius); }

ObstacleSet withDefenseAreas() {
  ObstacleSet set(kRobotRadius);
  set.add(StaticRectangle{Vec2(-4.5, -1.0), Vec2(-3.5, 1.0)});
  set.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
  return set;
}

struct Task {
  Vec2 goal = Vec2::Zero();
  double heading_rad = 0.0;
};

class Loop {
 public:
  Loop(NavigationStrategy& strategy, const RobotState& start, const Task& task,
       const ObstacleSet& obstacles)
      : strategy_(strategy),
        state_(start),
        task_(task),
        obstacles_(obstacles),
        seen_(kVisionDelayCycles + 1, start),
        pending_(kActuationDelayCycles, SentCommand{}) {}

  PlanningInput input() const {
    PlanningInput in;
    in.now_s = now_s_;
    in.cycle_dt_s = kDt;
    in.vision = seen_.front();
    in.filtered = seen_.front();
    in.recent_commands = commands_;
    in.target_position_m = task_.goal;
    in.target_heading_rad = task_.heading_rad;
    in.limits = kLimits;
    in.angular = kAngular;
    in.obstacles = obstacles_;
    return in;
  }

  PlanningOutput step() {
    const PlanningOutput out = strategy_.plan(input());
    const SentCommand sent{now_s_, out.command_velocity_mps, out.command_omega_radps};
    commands_.push_back(sent);
    while (!commands_.empty() && commands_.front().t_s < now_s_ - 0.3) commands_.pop_front();
    pending_.push_back(sent);
    const SentCommand acting = pending_.front();
    pending_.pop_front();
    state_ =
        applyCommand(state_, acting.velocity_mps, acting.omega_radps, kDt, {kLimits, kAngular});
    seen_.push_back(state_);
    seen_.pop_front();
    now_s_ += kDt;
    return out;
  }

  bool atGoal(const Vec2& goal, double tolerance_m = 0.03) const {
    return (state_.position_m - goal).norm() < tolerance_m && state_.velocity_mps.norm() < 0.2 &&
           std::abs(wrapAngle(state_.heading_rad - task_.heading_rad)) < 0.05;
  }

  /// Runs until at the goal (true) or max_s elapsed (false).
  bool runToGoal(double max_s, const Vec2& goal) {
    while (now_s_ < max_s) {
      step();
      if (atGoal(goal)) return true;
    }
    return false;
  }

  const RobotState& state() const { return state_; }
  double now() const { return now_s_; }

 private:
  NavigationStrategy& strategy_;
  RobotState state_;
  Task task_;
  ObstacleSet obstacles_;
  std::deque<SentCommand> commands_;
  std::deque<RobotState> seen_;      // the last true states, oldest (what vision shows) first
  std::deque<SentCommand> pending_;  // sent, not yet acting, oldest first
  double now_s_ = 0.0;
};

RobotState at(const Vec2& p, double heading = 0.0) {
  RobotState s;
  s.position_m = p;
  s.heading_rad = heading;
  return s;
}

/// Smallest clearance of `out`'s samples against `obstacles`, skipping the samples of an
/// initial escape (start inside) until the plan first reaches free space.
double planClearance(const PlanningOutput& out, const ObstacleSet& obstacles) {
  double clearance = std::numeric_limits<double>::infinity();
  bool escaping = true;
  for (const TrajectoryPoint& p : out.samples) {
    const double d = obstacles.distance(p.position_m, p.t_s);
    if (escaping && d < 0.0) continue;
    escaping = false;
    clearance = std::min(clearance, d);
  }
  return clearance;
}

void expectSameOutput(const PlanningOutput& a, const PlanningOutput& b) {
  ASSERT_EQ(a.command_velocity_mps, b.command_velocity_mps);
  ASSERT_EQ(a.command_omega_radps, b.command_omega_radps);
  ASSERT_EQ(a.planned_from.position_m, b.planned_from.position_m);
  ASSERT_EQ(a.planned_from.velocity_mps, b.planned_from.velocity_mps);
  ASSERT_EQ(a.estimated_time_to_goal_s, b.estimated_time_to_goal_s);
  ASSERT_EQ(a.reference_position_m, b.reference_position_m);
  ASSERT_EQ(a.goal_moved, b.goal_moved);
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.start_escaped, b.start_escaped);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i].t_s, b.samples[i].t_s);
    ASSERT_EQ(a.samples[i].position_m, b.samples[i].position_m);
  }
}

params::Node yaml(const std::string& text) { return params::parseYaml(text, "test"); }

class StrategyContract : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<NavigationStrategy> make(std::uint64_t seed = 1) const {
    return makeStrategy(GetParam(), params::Node{}, seed);
  }
};

TEST_P(StrategyContract, NameMatchesRegistry) { EXPECT_EQ(make()->name(), GetParam()); }

TEST_P(StrategyContract, DefaultsYamlRoundTrips) {
  const std::string yaml = strategyDefaultsYaml(GetParam());
  EXPECT_FALSE(yaml.empty());
  EXPECT_NO_THROW(makeStrategy(GetParam(), params::parseYaml(yaml, "defaults"), 1));
  // Every declared parameter is in the defaults, and the hash follows the values.
  EXPECT_EQ(strategyParameters(GetParam(), params::Node{}).size(),
            strategyParameters(GetParam(), params::parseYaml(yaml, "defaults")).size());
}

// --print-defaults with --set shows what a run would use, and refuses what it would refuse
// (navbench sweep range-checks planner values with it before any run).
TEST(StrategyDefaults, ShowTheGivenValuesAndRefuseValuesOutOfRange) {
  params::Node tree;
  params::applyOverride(tree, "command_lookahead_cycles=7.5");
  EXPECT_NE(strategyDefaultsYaml("tbb", tree).find("command_lookahead_cycles: 7.5  #"),
            std::string::npos);
  EXPECT_NE(strategyDefaultsYaml("tbb").find("command_lookahead_cycles: 6.0  #"),
            std::string::npos);
  params::Node negative;
  params::applyOverride(negative, "command_lookahead_cycles=-1");
  EXPECT_THROW(strategyDefaultsYaml("tbb", negative), params::Error);
}

TEST_P(StrategyContract, RejectsUnknownAndIllTypedParameters) {
  try {
    makeStrategy(GetParam(), yaml("no_such_key: 1"), 1);
    FAIL() << "unknown key accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_key"), std::string::npos) << what;
    EXPECT_NE(what.find("test:1"), std::string::npos) << what;  // where it came from
    EXPECT_NE(what.find(GetParam()), std::string::npos) << what;
  }
  // The first documented key, given a value of the wrong type.
  const std::string key = strategyParameters(GetParam(), params::Node{}).front().path;
  try {
    makeStrategy(GetParam(), yaml(key + ": [1, 2]"), 1);
    FAIL() << "ill-typed value accepted for " << key;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST_P(StrategyContract, NonFiniteInputThrows) {
  auto strategy = make();
  Loop loop(*strategy, at(Vec2(0, 0)), {Vec2(1, 1), 0.0}, emptySet());
  PlanningInput in = loop.input();
  in.target_position_m.x() = std::nan("");
  EXPECT_THROW(strategy->plan(in), std::invalid_argument);
  in = loop.input();
  in.vision.velocity_mps.y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(strategy->plan(in), std::invalid_argument);
}

TEST_P(StrategyContract, FillsTheOutput) {
  auto strategy = make();
  Loop loop(*strategy, at(Vec2(-1.0, -0.5)), {Vec2(1.5, 1.0), 1.0}, emptySet());
  const PlanningOutput out = loop.step();
  ASSERT_GE(out.samples.size(), 2U);
  EXPECT_EQ(out.samples.front().t_s, 0.0);
  EXPECT_LT((out.samples.front().position_m - Vec2(-1.0, -0.5)).norm(), 1e-6);
  EXPECT_LT((out.samples.back().position_m - Vec2(1.5, 1.0)).norm(), 0.05);
  for (std::size_t i = 1; i < out.samples.size(); ++i) {
    const double dt = out.samples[i].t_s - out.samples[i - 1].t_s;
    EXPECT_GT(dt, 0.0);
    EXPECT_LE(dt, 0.05 + 1e-9);
  }
  // Free space, from rest: at least the obstacle-free bang-bang time (2.09 s for 2.96 m at
  // 3 m/s^2 rest to rest, triangle: 2 sqrt(d / a)), and not absurdly more.
  const double optimal_s = 2.0 * std::sqrt((Vec2(2.5, 1.5)).norm() / 3.0);
  EXPECT_GE(out.estimated_time_to_goal_s, optimal_s - 1e-6);
  EXPECT_LE(out.estimated_time_to_goal_s, 4.0 * optimal_s);
  EXPECT_GT(out.command_velocity_mps.dot(Vec2(2.5, 1.5)), 0.0);
  EXPECT_GT(out.command_omega_radps, 0.0);  // turning toward +1 rad
  EXPECT_FALSE(out.goal_moved);
  EXPECT_FALSE(out.start_escaped);
  EXPECT_EQ(out.status, PlanStatus::kOk) << planStatusName(out.status);
}

TEST_P(StrategyContract, ReachesTheGoalInAnEmptyField) {
  const std::vector<std::pair<Vec2, Task>> cases{
      {Vec2(-3.0, -2.0), {Vec2(3.0, 2.0), 0.5}},
      {Vec2(1.0, 0.5), {Vec2(1.3, 0.4), -2.5}},
      {Vec2(2.0, -1.0), {Vec2(-2.5, 2.5), 3.0}},
  };
  for (const auto& [start, task] : cases) {
    auto strategy = make();
    Loop loop(*strategy, at(start, -1.0), task, emptySet());
    EXPECT_TRUE(loop.runToGoal(10.0, task.goal))
        << GetParam() << " from " << start.transpose() << " ended at "
        << loop.state().position_m.transpose() << " v " << loop.state().velocity_mps.norm();
  }
}

TEST_P(StrategyContract, NeverPlansThroughAStaticObstacle) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> px(-3.0, 3.0), py(-2.5, 2.5), pr(0.09, 0.3);
  int scenes = 0;
  while (scenes < 12) {
    ObstacleSet obstacles = withDefenseAreas();
    for (int k = 0; k < 5; ++k) obstacles.add(StaticCircle{Vec2(px(rng), py(rng)), pr(rng)});
    const Vec2 start(px(rng), py(rng));
    const Vec2 goal(px(rng), py(rng));
    if (obstacles.distance(start, 0.0) < 0.05 || obstacles.distance(goal, 0.0) < 0.05) continue;
    ++scenes;
    auto strategy = make();
    Loop loop(*strategy, at(start), {goal, 0.0}, obstacles);
    for (int cycle = 0; cycle < 90; ++cycle) {
      const PlanningOutput out = loop.step();
      ASSERT_GE(planClearance(out, obstacles), -1e-6)
          << GetParam() << " scene " << scenes << " cycle " << cycle << " start "
          << start.transpose() << " goal " << goal.transpose();
    }
  }
}

TEST_P(StrategyContract, EscapesWhenStartIsInsideAnObstacle) {
  ObstacleSet obstacles = withDefenseAreas();
  obstacles.add(StaticCircle{Vec2(0.0, 0.0), 0.2});                // inflated radius 0.29
  for (const Vec2& start : {Vec2(0.05, 0.02), Vec2(-3.8, 0.3)}) {  // in the circle; in the area
    auto strategy = make();
    const Task task{Vec2(1.5, 1.0), 0.0};
    Loop loop(*strategy, at(start), task, obstacles);
    const PlanningOutput first = loop.step();
    EXPECT_TRUE(first.start_escaped) << GetParam();
    EXPECT_EQ(first.status, PlanStatus::kStartBlocked) << planStatusName(first.status);
    EXPECT_GE(planClearance(first, obstacles), -1e-6) << GetParam();
    EXPECT_TRUE(loop.runToGoal(10.0, task.goal))
        << GetParam() << " from " << start.transpose() << " ended at "
        << loop.state().position_m.transpose();
  }
}

TEST_P(StrategyContract, StopsAtTheNearestFreePointWhenTheGoalIsInsideAnObstacle) {
  ObstacleSet obstacles = emptySet();
  obstacles.add(StaticCircle{Vec2(2.0, 0.0), 0.2});  // inflated radius 0.29
  auto strategy = make();
  Loop loop(*strategy, at(Vec2(0.0, 0.0)), {Vec2(2.05, 0.0), 0.0}, obstacles);
  const PlanningOutput first = loop.step();
  EXPECT_TRUE(first.goal_moved) << GetParam();
  EXPECT_EQ(first.status, PlanStatus::kGoalMoved) << planStatusName(first.status);
  const Vec2 end = first.samples.back().position_m;
  EXPECT_GE(obstacles.distance(end, 1e3), -1e-6);
  // The nearest free point to (2.05, 0) is (2.29, 0), on the far side of the circle. Allow
  // 12 cm along the boundary: the visibility graph's octagon has its vertices there.
  EXPECT_LT((end - Vec2(2.29, 0.0)).norm(), 0.12) << end.transpose();
  EXPECT_GT(end.x(), 2.0);
  for (int i = 0; i < 360; ++i) loop.step();
  EXPECT_LT(loop.state().velocity_mps.norm(), 0.2);
  EXPECT_GE(obstacles.distance(loop.state().position_m, 0.0), -0.02);
  EXPECT_LT((loop.state().position_m - Vec2(2.0, 0.0)).norm(), 0.29 + 0.06);
}

// Moving robots make the samplers draw from their RNGs every cycle.
ObstacleSet movingScene() {
  ObstacleSet set = withDefenseAreas();
  set.add(MovingCircle{Vec2(0.0, 0.1), Vec2(0.0, -0.8), 0.09, 0.8});
  set.add(MovingCircle{Vec2(1.0, -0.6), Vec2(-0.5, 0.5), 0.09, 0.8});
  set.add(StaticCircle{Vec2(-1.0, -0.1), 0.09});
  return set;
}

TEST_P(StrategyContract, DeterministicForAFixedSeed) {
  auto a = make(42);
  auto b = make(42);
  const Task task{Vec2(2.5, 0.2), 1.0};
  Loop la(*a, at(Vec2(-2.5, -0.3)), task, movingScene());
  Loop lb(*b, at(Vec2(-2.5, -0.3)), task, movingScene());
  for (int cycle = 0; cycle < 60; ++cycle) {
    SCOPED_TRACE(cycle);
    expectSameOutput(la.step(), lb.step());
  }
}

TEST_P(StrategyContract, ResetPlansLikeAFreshInstance) {
  auto used = make(5);
  const Task task{Vec2(2.5, 0.2), 1.0};
  {
    Loop warmup(*used, at(Vec2(-2.5, -0.3)), task, movingScene());
    for (int cycle = 0; cycle < 40; ++cycle) warmup.step();
  }
  used->reset();
  auto fresh = make(5);
  // A different task after the reset: nothing of the old one may leak into the new plans.
  const Task next{Vec2(-1.5, 1.8), -2.0};
  Loop lu(*used, at(Vec2(1.0, -1.0)), next, movingScene());
  Loop lf(*fresh, at(Vec2(1.0, -1.0)), next, movingScene());
  for (int cycle = 0; cycle < 30; ++cycle) {
    SCOPED_TRACE(cycle);
    expectSameOutput(lu.step(), lf.step());
  }
  EXPECT_TRUE(lu.runToGoal(10.0, next.goal)) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, StrategyContract, ::testing::ValuesIn(strategyNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

TEST(StrategyRegistry, NamesAreSortedAndIncludeTheThesisStrategies) {
  const auto names = strategyNames();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const char* n : {"tbb", "tbbes", "tbbes_fb", "vg"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST(StrategyRegistry, UnknownNameListsTheKnownOnes) {
  try {
    makeStrategy("warp_drive", params::Node{}, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("warp_drive"), std::string::npos) << what;
    EXPECT_NE(what.find("tbbes"), std::string::npos) << what;
  }
  EXPECT_THROW(strategyDefaultsYaml("warp_drive"), std::invalid_argument);
}

TEST(StrategyRegistry, EachVariantAcceptsOnlyItsOwnParameters) {
  EXPECT_NO_THROW(makeStrategy("tbbes", yaml("delay_s: 0.05"), 1));
  EXPECT_THROW(makeStrategy("tbb", yaml("delay_s: 0.05"), 1), std::invalid_argument);
  EXPECT_NO_THROW(makeStrategy("tbbes_fb", yaml("position_gain_per_s: 1.0"), 1));
  EXPECT_THROW(makeStrategy("tbbes", yaml("position_gain_per_s: 1.0"), 1), std::invalid_argument);
  EXPECT_THROW(makeStrategy("vg", yaml("min_speed_mps: fast"), 1), std::invalid_argument);
  EXPECT_THROW(makeStrategy("vg", yaml("circle_sides: 2.5"), 1), std::invalid_argument);
  EXPECT_THROW(makeStrategy("vg", yaml("min_speed_mps: -1"), 1), std::invalid_argument);
  EXPECT_THROW(makeStrategy("vg", yaml("min_speed_mps: 4"), 1), std::invalid_argument);
  EXPECT_THROW(makeStrategy("tbb", yaml("[1, 2]"), 1), std::invalid_argument);
  EXPECT_THROW(makeStrategy("tbb", yaml("hold_end_s: .nan"), 1), std::invalid_argument);
}

TEST(StrategyRegistry, AnErrorNamesTheStrategyTheFileLineAndTheKey) {
  try {
    makeStrategy("tbbes", yaml("delay_s: 0.05\nhold_end_s: -1"), 1);
    FAIL();
  } catch (const params::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "strategy 'tbbes': test:2: hold_end_s: must be >= 0 s, got -1");
  }
}

TEST(StrategyRegistry, ParametersAndTheirHashFollowTheValues) {
  const auto defaults = strategyParameters("tbb", params::Node{});
  const auto off = strategyParameters("tbb", yaml("delay_margin: false"));
  ASSERT_EQ(defaults.size(), off.size());
  EXPECT_NE(params::hashFields(defaults), params::hashFields(off));
  EXPECT_EQ(params::hashFields(defaults), params::hashFields(strategyParameters("tbb", {})));
  bool found = false;
  for (const auto& f : off) {
    if (f.path == "delay_margin") {
      found = true;
      EXPECT_EQ(f.default_text, "false");
    }
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace navbench::planner
