// navbench-planner: one team's planner service. It tracks the world from VISION, takes
// navigation tasks from NAV_TASK and the game state from REFEREE, plans every robot of its
// team with a task through the chosen strategy, and publishes the team's commands, one
// NAV_TELEMETRY batch per cycle (planner_messages.cpp), then its lockstep SYNC. All logic is
// in TeamPlanner; this file only converts messages and runs the loop.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/common/params.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/next_frame_queue.hpp"
#include "navbench/node/param_options.hpp"
#include "navbench/node/validate.hpp"
#include "navbench/node/wire.hpp"
#include "navbench/planner/strategy_registry.hpp"
#include "navbench/planner/team_planner.hpp"
#include "navbench/planner/world_model.hpp"
#include "nbmsg/nav_task_t.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "nbmsg/team_t.hpp"
#include "nbmsg/vision_frame_t.hpp"
#include "planner_config.hpp"
#include "planner_messages.hpp"

namespace nb = navbench;
namespace node = navbench::node;
namespace planner = navbench::planner;

namespace {

constexpr const char* kProgram = "navbench-planner";
constexpr const char* kVersion = "0.2.0";

using node::teamFromWire;
using node::wireTeam;

// The node's one wall clock: the planning time in NAV_TELEMETRY and OMPL's safety cap.
double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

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

  // The frame tick: SIM_TRUTH(k), the simulator's last message of frame k, in lockstep;
  // each VISION frame, after onVision, on an external simulator (--tick vision).
  void onFrameEnd(const node::FrameTick& tick) {
    applyPending(tick.utime);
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
        bus_.report().reject("vision_unknown_team",
                             "VISION frame " + std::to_string(frame.frame_number) + ": robot " +
                                 std::to_string(d.id) + " has team " +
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
      bus_.report().reject(
          std::string("vision_") + planner::rejectReasonName(rejected.reason),
          "VISION frame " + std::to_string(frame.frame_number) + ": " + rejected.message);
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
          "unknown_action",
          where + ": unknown action " + std::to_string(static_cast<int>(msg.action))};
    }
    if (rejected) bus_.report().reject("task_" + rejected->kind, rejected->message);
  }

  void applyReferee(const nbmsg::referee_state_t& msg) {
    switch (msg.game_state) {
      case nbmsg::referee_state_t::GAME_HALT:
        planner_.setGamePhase(planner::GamePhase::kHalt);
        break;
      case nbmsg::referee_state_t::GAME_STOP:
        planner_.setGamePhase(planner::GamePhase::kStop);
        break;
      case nbmsg::referee_state_t::GAME_RUNNING:
        planner_.setGamePhase(planner::GamePhase::kRunning);
        break;
      default:
        bus_.report().reject(
            "referee_unknown_state",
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
    // One batch per cycle with every robot that has a task (none: nothing to say).
    const navbench::planner_node::CycleStamp stamp{last_vision_.utime, last_vision_.frame_number,
                                                   planner_.team(), planner_.params().strategy};
    const nbmsg::nav_telemetry_batch_t batch =
        navbench::planner_node::telemetryBatch(cycles, stamp);
    if (!batch.robots.empty()) bus_.publish(node::kChannelNavTelemetry, batch);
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

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Runs the node until the lockstep ends; returns the exit status.
int serve(const node::Args& args, const navbench::planner_node::PlannerNodeConfig& config,
          const nb::params::Node& strategy_params) {
  const nb::Team team = nb::parseTeam(args.str("team"));
  planner::TeamPlanner team_planner(
      team, navbench::planner_node::teamParams(config, strategy_params), steadySeconds);
  node::installStopSignals();
  node::Bus bus(kProgram, args.str("lcm-url"));
  PlannerNode planner_node(bus, team_planner, planner::WorldModelParams{});
  const std::string name =
      args.str("name").empty() ? std::string("planner-") + nb::teamName(team) : args.str("name");
  node::LockstepParticipant participant(
      bus, name, kVersion, navbench::planner_node::configHash(config, strategy_params),
      node::tickSource(args),
      [&planner_node](const node::FrameTick& tick) { planner_node.onFrameEnd(tick); });
  const int code = participant.run();
  std::cerr << kProgram << " (" << name << ", " << config.strategy
            << "): " << participant.framesHandled() << " frames, " << bus.report().total()
            << " rejected inputs\n"
            << bus.report().summary();
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  node::Args args(kProgram,
                  "One team's planner: VISION + NAV_TASK + REFEREE in, COMMANDS_<TEAM> + "
                  "NAV_TELEMETRY out, in lockstep with navbench-sim. --params takes one section "
                  "per strategy or one bare section; --set keys are the strategy's own.");
  navbench::planner_node::declareOptions(args);
  try {
    if (!args.parse(argc, argv)) return 0;
    if (args.on("list-strategies")) {
      for (const auto& name : planner::strategyNames()) std::cout << name << "\n";
      return 0;
    }
    const std::string strategy = args.str("strategy");
    const auto names = planner::strategyNames();
    if (std::find(names.begin(), names.end(), strategy) == names.end()) {
      throw std::invalid_argument("unknown strategy '" + strategy + "' (known: " + joined(names) +
                                  ")");
    }
    if (node::printDefaultsRequested(args)) {
      // With --params and --set applied (and checked): what a run would use.
      std::cout << planner::strategyDefaultsYaml(
                       strategy, navbench::planner_node::strategyParams(args, strategy))
                << std::endl;
      return 0;
    }
    const auto config = navbench::planner_node::nodeConfig(args);
    return serve(args, config, navbench::planner_node::strategyParams(args, strategy));
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
