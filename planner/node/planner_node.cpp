// navbench-planner: one team's planner service. It tracks the world from VISION, takes
// navigation tasks from NAV_TASK and the game state from REFEREE, plans every robot of its
// team with a task through the chosen strategy, and publishes the team's commands, one
// NAV_TELEMETRY per planned robot, then its lockstep SYNC. All logic is in TeamPlanner; this
// file only converts messages and runs the loop.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "navbench/common/field.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/next_frame_queue.hpp"
#include "navbench/node/validate.hpp"
#include "navbench/node/wire.hpp"
#include "navbench/planner/strategy_registry.hpp"
#include "navbench/planner/team_planner.hpp"
#include "navbench/planner/world_model.hpp"
#include "nbmsg/nav_task_t.hpp"
#include "nbmsg/nav_telemetry_t.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "nbmsg/team_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace nb = navbench;
namespace node = navbench::node;
namespace planner = navbench::planner;

namespace {

constexpr const char* kProgram = "navbench-planner";
constexpr const char* kVersion = "0.2.0";

using node::teamFromWire;
using node::wireTeam;

class PlannerNode {
 public:
  PlannerNode(node::Bus& bus, planner::TeamPlanner& team_planner,
              const planner::WorldModelParams& world_params)
      : bus_(bus), planner_(team_planner), world_(world_params) {
    bus_.subscribe<nbmsg::vision_frame_t>(
        node::kChannelVision,
        [this](const nbmsg::vision_frame_t& frame, const std::string&) { onVision(frame); });
    bus_.subscribe<nbmsg::nav_task_t>(
        node::kChannelNavTask,
        [this](const nbmsg::nav_task_t& task, const std::string&) { onTask(task); });
    bus_.subscribe<nbmsg::referee_state_t>(
        node::kChannelReferee,
        [this](const nbmsg::referee_state_t& state, const std::string&) { onReferee(state); });
  }

  // The lockstep frame tick (SIM_TRUTH(k) is the simulator's last message of frame k).
  void onFrameEnd(const nbmsg::sim_truth_t& truth) {
    applyPending(truth.utime);
    if (!have_vision_ || planned_frame_ == last_vision_.frame_number) return;
    planned_frame_ = last_vision_.frame_number;
    const double now_s = nb::utimeToSeconds(last_vision_.utime);
    const std::vector<planner::RobotCycle> cycles = planner_.cycle(now_s, world_);
    publish(cycles);
  }

 private:
  void onVision(const nbmsg::vision_frame_t& frame) {
    // A frame with one impossible value is dropped whole (node/validate.hpp): the rest of
    // it would still move the tracked world and the frame the next cycle plans for.
    if (auto problem = node::checkVision(frame)) {
      bus_.report().reject("vision_" + problem->kind, problem->detail);
      return;
    }
    std::vector<planner::RobotObservation> robots;
    robots.reserve(frame.robots.size());
    for (const auto& d : frame.robots) {
      const auto team = teamFromWire(d.team);
      if (!team) {
        bus_.report().reject("vision_unknown_team", "VISION frame " + std::to_string(frame.frame_number) +
                                                        ": robot " + std::to_string(d.id) + " has team " +
                                                        std::to_string(static_cast<int>(d.team)));
        continue;
      }
      robots.push_back({nb::RobotKey{*team, d.id}, nb::Vec2(d.x, d.y), d.theta, d.confidence});
    }
    std::vector<planner::BallObservation> balls;
    for (const auto& b : frame.balls) balls.push_back({nb::Vec2(b.x, b.y), b.confidence});
    const planner::UpdateReport report =
        world_.update(nb::utimeToSeconds(frame.capture_utime), robots, balls);
    for (const auto& rejected : report.rejected) {
      // Low confidence and duplicates are vision's normal noise, not bad input.
      if (rejected.reason == planner::RejectReason::kLowConfidence ||
          rejected.reason == planner::RejectReason::kDuplicate) {
        continue;
      }
      bus_.report().reject(std::string("vision_") + planner::rejectReasonName(rejected.reason),
                           "VISION frame " + std::to_string(frame.frame_number) + ": " +
                               rejected.message);
    }
    last_vision_ = frame;
    have_vision_ = true;
  }

  // Tasks and game states from other participants are applied only once the frame they were
  // sent in is over. In lockstep a message sent during frame k may arrive before or after
  // this process handles frame k; holding it until frame k+1 makes the outcome independent
  // of that race, so the same run gives the same log.
  void onTask(const nbmsg::nav_task_t& task) { pending_.push(task.utime, task); }
  void onReferee(const nbmsg::referee_state_t& state) { pending_.push(state.utime, state); }

  void applyPending(std::int64_t frame_utime) {
    for (const Input& input : pending_.takeDue(frame_utime)) {
      if (const auto* task = std::get_if<nbmsg::nav_task_t>(&input)) {
        applyTask(*task);
      } else {
        applyReferee(std::get<nbmsg::referee_state_t>(input));
      }
    }
  }

  void applyTask(const nbmsg::nav_task_t& msg) {
    const auto team = teamFromWire(msg.team);
    const std::string where = "NAV_TASK task " + std::to_string(msg.task_id);
    if (!team) {
      bus_.report().reject("task_unknown_team",
                           where + ": team " + std::to_string(static_cast<int>(msg.team)));
      return;
    }
    if (*team != planner_.team()) return;  // the other team's planner takes it
    std::optional<planner::TaskRejection> rejected;
    if (msg.action == nbmsg::nav_task_t::ACTION_CANCEL) {
      rejected = planner_.cancel(msg.task_id);
    } else if (msg.action == nbmsg::nav_task_t::ACTION_GO) {
      planner::NavTask task;
      task.task_id = msg.task_id;
      task.robot_id = msg.robot_id;
      task.target_m = nb::Vec2(msg.target_x, msg.target_y);
      task.target_heading_rad = msg.target_theta;
      task.target_velocity_mps = nb::Vec2(msg.target_vx, msg.target_vy);
      task.avoid_defense_areas = msg.avoid_defense_areas;
      task.max_speed_mps = msg.max_speed;
      rejected = planner_.submit(task);
    } else {
      rejected = planner::TaskRejection{
          "unknown_action", where + ": unknown action " + std::to_string(static_cast<int>(msg.action))};
    }
    if (rejected) bus_.report().reject("task_" + rejected->kind, rejected->message);
  }

  void applyReferee(const nbmsg::referee_state_t& msg) {
    switch (msg.game_state) {
      case nbmsg::referee_state_t::GAME_HALT: planner_.setGamePhase(planner::GamePhase::kHalt); break;
      case nbmsg::referee_state_t::GAME_STOP: planner_.setGamePhase(planner::GamePhase::kStop); break;
      case nbmsg::referee_state_t::GAME_RUNNING:
        planner_.setGamePhase(planner::GamePhase::kRunning);
        break;
      default:
        bus_.report().reject("referee_unknown_state",
                             "REFEREE: game_state " + std::to_string(static_cast<int>(msg.game_state)));
    }
  }

  void publish(const std::vector<planner::RobotCycle>& cycles) {
    nbmsg::team_commands_t commands{};
    commands.utime = last_vision_.utime;
    commands.team = wireTeam(planner_.team());
    commands.vision_frame = last_vision_.frame_number;
    for (const planner::RobotCycle& c : cycles) {
      nbmsg::robot_command_t command{};
      command.id = static_cast<int16_t>(c.robot_id);
      command.frame = nbmsg::robot_command_t::FRAME_FIELD;
      command.vx = c.command_velocity_mps.x();
      command.vy = c.command_velocity_mps.y();
      command.omega = c.command_omega_radps;
      commands.commands.push_back(command);
    }
    commands.num_commands = static_cast<int16_t>(commands.commands.size());
    bus_.publish(planner_.team() == nb::Team::kBlue ? node::kChannelCommandsBlue
                                                    : node::kChannelCommandsYellow,
                 commands);
    for (const planner::RobotCycle& c : cycles) {
      if (c.has_telemetry) bus_.publish(node::kChannelNavTelemetry, telemetry(c));
    }
  }

  nbmsg::nav_telemetry_t telemetry(const planner::RobotCycle& c) const {
    nbmsg::nav_telemetry_t t{};
    t.utime = last_vision_.utime;
    t.vision_frame = last_vision_.frame_number;
    t.team = wireTeam(planner_.team());
    t.robot_id = static_cast<int16_t>(c.robot_id);
    t.task_id = c.task_id;
    t.state = static_cast<int8_t>(c.state);
    t.strategy = planner_.params().strategy;
    t.goal_x = c.goal_m.x();
    t.goal_y = c.goal_m.y();
    t.distance_to_goal = c.distance_to_goal_m;
    t.estimated_time_to_goal = c.estimated_time_to_goal_s;
    t.elapsed_time = c.elapsed_time_s;
    t.vision_x = c.vision.position_m.x();
    t.vision_y = c.vision.position_m.y();
    t.vision_vx = c.vision.velocity_mps.x();
    t.vision_vy = c.vision.velocity_mps.y();
    t.filtered_x = c.filtered.position_m.x();
    t.filtered_y = c.filtered.position_m.y();
    t.filtered_vx = c.filtered.velocity_mps.x();
    t.filtered_vy = c.filtered.velocity_mps.y();
    t.predicted_x = c.predicted.position_m.x();
    t.predicted_y = c.predicted.position_m.y();
    t.predicted_vx = c.predicted.velocity_mps.x();
    t.predicted_vy = c.predicted.velocity_mps.y();
    t.reference_x = c.reference_position_m.x();
    t.reference_y = c.reference_position_m.y();
    t.reference_vx = c.reference_velocity_mps.x();
    t.reference_vy = c.reference_velocity_mps.y();
    t.expected_x = c.expected_position_m.x();
    t.expected_y = c.expected_position_m.y();
    t.position_error = c.position_error_m;
    t.accumulated_position_error = c.accumulated_position_error_m;
    t.time_error = c.time_error_s;
    t.old_goal_distance = c.old_goal_distance_m;
    t.new_goal_distance = c.new_goal_distance_m;
    t.command_vx = c.command_velocity_mps.x();
    t.command_vy = c.command_velocity_mps.y();
    t.command_omega = c.command_omega_radps;
    t.planning_time_us = c.planning_time_us;
    // A plan longer than the message can hold keeps its start and end, thinned evenly.
    const std::size_t n = c.samples.size();
    const std::size_t max_samples = 400;
    const std::size_t step = n > max_samples ? (n + max_samples - 1) / max_samples : 1;
    for (std::size_t i = 0; i < n; i += step) t.samples.push_back(sample(c.samples[i]));
    if (n > 0 && (n - 1) % step != 0) t.samples.push_back(sample(c.samples.back()));
    t.num_samples = static_cast<int16_t>(t.samples.size());
    return t;
  }

  static nbmsg::trajectory_sample_t sample(const planner::TrajectoryPoint& p) {
    nbmsg::trajectory_sample_t s{};
    s.t = p.t_s;
    s.x = p.position_m.x();
    s.y = p.position_m.y();
    s.vx = p.velocity_mps.x();
    s.vy = p.velocity_mps.y();
    return s;
  }

  // One queue for both kinds keeps their arrival order.
  using Input = std::variant<nbmsg::nav_task_t, nbmsg::referee_state_t>;

  node::Bus& bus_;
  planner::TeamPlanner& planner_;
  planner::WorldModel world_;
  nbmsg::vision_frame_t last_vision_{};
  bool have_vision_ = false;
  std::int64_t planned_frame_ = -1;
  node::NextFrameQueue<Input> pending_;
};

// The strategy's section of the parameter file: a file may hold sections for several
// strategies (so one file serves a whole comparison) or be the bare section itself.
YAML::Node strategySection(const std::string& path, const std::string& strategy) {
  if (path.empty()) return YAML::Node(YAML::NodeType::Map);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument("--params " + path + ": " + error.what());
  }
  if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw std::invalid_argument("--params " + path + ": expected a mapping");
  const auto names = planner::strategyNames();
  bool sectioned = false;
  for (const auto& entry : root) {
    const auto key = entry.first.as<std::string>();
    if (std::find(names.begin(), names.end(), key) != names.end()) sectioned = true;
  }
  if (!sectioned) return root;
  for (const auto& entry : root) {
    const auto key = entry.first.as<std::string>();
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      throw std::invalid_argument("--params " + path + ": section '" + key +
                                  "' is not a strategy name");
    }
  }
  return root[strategy] ? root[strategy] : YAML::Node(YAML::NodeType::Map);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  node::Args args(kProgram,
                  "One team's planner: VISION + NAV_TASK + REFEREE in, COMMANDS_<TEAM> + "
                  "NAV_TELEMETRY out, in lockstep with navbench-sim.");
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("team", "blue", "blue or yellow");
  args.option("strategy", "tbbes", "navigation strategy (--list-strategies)");
  args.option("params", "", "YAML file with strategy parameters (sections per strategy, or one bare section)");
  args.option("name", "", "participant name in READY and SYNC (default planner-<team>)");
  args.option("division", "B", "field geometry: A or B");
  args.option("seed", "1", "seed of the strategies' sampling");
  args.option("vmax", "3.0", "robot speed limit, m/s");
  args.option("accel", "3.0", "robot acceleration limit, m/s^2");
  args.option("brake", "3.0", "robot braking limit, m/s^2");
  args.option("finish-tolerance-m", "0.03", "Finish: distance to the target below this, m");
  args.option("finish-speed-mps", "0.2", "Finish: speed below this, m/s");
  args.flag("list-strategies", "print the registered strategies and exit");
  args.flag("print-defaults", "print the chosen strategy's default parameters as YAML and exit");
  try {
    if (!args.parse(argc, argv)) return 0;
    if (args.on("list-strategies")) {
      for (const auto& name : planner::strategyNames()) std::cout << name << "\n";
      return 0;
    }
    const std::string strategy = args.str("strategy");
    const auto names = planner::strategyNames();
    if (std::find(names.begin(), names.end(), strategy) == names.end()) {
      throw std::invalid_argument("unknown strategy '" + strategy + "' (known: " + joined(names) + ")");
    }
    if (args.on("print-defaults")) {
      std::cout << planner::strategyDefaultsYaml(strategy) << std::endl;
      return 0;
    }
    const nb::Team team = nb::parseTeam(args.str("team"));
    planner::TeamPlannerParams params;
    params.strategy = strategy;
    params.strategy_params = strategySection(args.str("params"), strategy);
    const long long seed = args.integer("seed");
    if (seed < 0) throw std::invalid_argument("--seed must be >= 0");
    params.seed = static_cast<std::uint64_t>(seed);
    params.field = nb::FieldGeometry::byDivision(args.str("division"));
    params.max_robots = params.field.max_robots_per_team;
    params.limits = {args.num("vmax"), args.num("accel"), args.num("brake")};
    params.finish_tolerance_m = args.num("finish-tolerance-m");
    params.finish_speed_mps = args.num("finish-speed-mps");
    if (!(params.finish_tolerance_m > 0.0) || !(params.finish_speed_mps > 0.0)) {
      throw std::invalid_argument("--finish-tolerance-m and --finish-speed-mps must be > 0");
    }
    planner::TeamPlanner team_planner(team, params);

    node::installStopSignals();
    node::Bus bus(kProgram, args.str("lcm-url"));
    PlannerNode planner_node(bus, team_planner, planner::WorldModelParams{});
    const std::string name =
        args.str("name").empty() ? std::string("planner-") + nb::teamName(team) : args.str("name");
    std::ostringstream config;
    config << strategy << ' ' << YAML::Dump(params.strategy_params) << ' ' << seed;
    const std::string config_hash = std::to_string(std::hash<std::string>{}(config.str()));
    node::LockstepParticipant participant(
        bus, name, kVersion, config_hash,
        [&planner_node](const nbmsg::sim_truth_t& truth) { planner_node.onFrameEnd(truth); });
    const int code = participant.run();
    std::cerr << kProgram << " (" << name << ", " << strategy << "): " << participant.framesHandled()
              << " frames, " << bus.report().total() << " rejected inputs\n"
              << bus.report().summary();
    return code;
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
