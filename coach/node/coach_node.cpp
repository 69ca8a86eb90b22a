// navbench-coach: plays a scenario file in lockstep (the thesis's TesterCoach). Converts
// SIM_TRUTH, NAV_TELEMETRY and REFEREE into navbench::coach inputs, runs one Coach step per
// frame, and publishes what it returns: SIM_CONTROL (setup, and stop at the end),
// NAV_TASK, REFEREE_COMMAND and TASK_EVENT. `--check FILE...` only validates scenarios.

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "navbench/coach/coach.hpp"
#include "navbench/coach/scenario.hpp"
#include "navbench/common/types.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/next_frame_queue.hpp"
#include "navbench/node/validate.hpp"
#include "nbmsg/nav_task_t.hpp"
#include "nbmsg/nav_telemetry_t.hpp"
#include "nbmsg/referee_command_t.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/task_event_t.hpp"
#include "nbmsg/team_t.hpp"

namespace nb = navbench;
namespace coach = navbench::coach;
namespace node = navbench::node;

namespace {

constexpr const char* kProgram = "navbench-coach";
constexpr const char* kVersion = "0.1.0";
// exit code when the simulator stopped before the scenario was done
constexpr int kIncomplete = 4;
constexpr int kSetupFailed = 5;

int8_t teamToWire(nb::Team team) {
  return team == nb::Team::kBlue ? nbmsg::team_t::BLUE : nbmsg::team_t::YELLOW;
}

int checkFiles(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << kProgram << ": error: --check needs at least one scenario file" << std::endl;
    return 1;
  }
  int failures = 0;
  for (int i = 2; i < argc; ++i) {
    try {
      const coach::Scenario scenario = coach::loadScenario(argv[i]);
      std::cout << argv[i] << ": ok: " << scenario.name << ", " << scenario.taskCount()
                << " tasks, others " << coach::othersBehaviourName(scenario.others) << std::endl;
    } catch (const coach::ScenarioError& error) {
      std::cerr << error.what() << std::endl;
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}

// The simulator options that make the simulator match the scenario.
std::string simArgs(const coach::Scenario& s) {
  std::ostringstream out;
  out << "--division " << s.field.division << " --realism " << s.realism << " --seed " << s.seed
      << " --vmax " << s.limits.vmax_mps << " --accel " << s.limits.accel_mps2 << " --brake "
      << s.limits.brake_mps2;
  return out.str();
}

class CoachNode {
 public:
  CoachNode(node::Bus& bus, coach::Scenario scenario, const coach::CoachConfig& config,
            bool stop_sim, bool quiet)
      : bus_(bus), coach_(std::move(scenario), config), stop_sim_(stop_sim), quiet_(quiet) {
    bus_.subscribe<nbmsg::nav_telemetry_t>(
        node::kChannelNavTelemetry,
        [this](const nbmsg::nav_telemetry_t& msg, const std::string&) { onTelemetryMessage(msg); });
    bus_.subscribe<nbmsg::referee_state_t>(
        node::kChannelReferee,
        [this](const nbmsg::referee_state_t& msg, const std::string&) { onRefereeMessage(msg); });
  }

  void onFrameEnd(const nbmsg::sim_truth_t& truth) {
    applyPending(truth.utime);
    if (failed_ || coach_.done()) return;
    std::vector<coach::RobotObservation> robots;
    for (const auto& robot : truth.robots) {
      if (robot.team != nbmsg::team_t::BLUE && robot.team != nbmsg::team_t::YELLOW) continue;
      coach::RobotObservation seen;
      seen.robot = nb::RobotKey{robot.team == nbmsg::team_t::BLUE ? nb::Team::kBlue
                                                                  : nb::Team::kYellow,
                                robot.id};
      seen.position_m = nb::Vec2(robot.x, robot.y);
      seen.velocity_mps = nb::Vec2(robot.vx, robot.vy);
      robots.push_back(seen);
    }
    coach::CoachOutput out;
    try {
      out = coach_.step(nb::utimeToSeconds(truth.utime), robots);
    } catch (const coach::CoachFailure& error) {
      std::cerr << kProgram << ": error: " << error.what() << std::endl;
      failed_ = true;
      publishStop(truth.utime);
      return;
    }
    publish(out, truth.utime);
  }

  int finish(int run_code) const {
    if (failed_) return kSetupFailed;
    const std::string summary = coach_.summary().text();
    if (!coach_.done()) {
      std::cerr << kProgram << ": the simulator stopped before the scenario was done: " << summary
                << std::endl;
      return kIncomplete;
    }
    return run_code;
  }

  void writeSummary(const std::string& path, const std::string& seed) const {
    if (path.empty()) return;
    const coach::CoachSummary& s = coach_.summary();
    nlohmann::json json = {{"scenario", coach_.scenario().name}, {"done", coach_.done()},
                           {"total", s.total},       {"finished", s.finished},
                           {"timed_out", s.timed_out}, {"halt_cut", s.halt_cut},
                           {"cancelled", s.cancelled}};
    if (!seed.empty()) json["run_seed"] = seed;
    std::ofstream(path) << json.dump(2) << "\n";
  }

 private:
  // Telemetry and game states from other participants count from the frame after the one
  // they were sent in. In lockstep a message sent during frame k can reach this process
  // before or after it handles frame k; deferring it to frame k+1 removes that race, so the
  // same scenario and seed give the same run (and the same log).
  void onTelemetryMessage(const nbmsg::nav_telemetry_t& msg) { pending_.push(msg.utime, msg); }
  void onRefereeMessage(const nbmsg::referee_state_t& msg) { pending_.push(msg.utime, msg); }
  void applyPending(std::int64_t frame_utime) {
    for (const Input& input : pending_.takeDue(frame_utime)) {
      if (const auto* telemetry = std::get_if<nbmsg::nav_telemetry_t>(&input)) {
        onTelemetry(*telemetry);
      } else {
        onReferee(std::get<nbmsg::referee_state_t>(input));
      }
    }
  }
  // One queue for both kinds keeps their arrival order.
  using Input = std::variant<nbmsg::nav_telemetry_t, nbmsg::referee_state_t>;
  node::NextFrameQueue<Input> pending_;

  void onTelemetry(const nbmsg::nav_telemetry_t& msg) {
    if (auto problem = node::checkTelemetry(msg)) {
      bus_.report().reject(problem->kind, problem->detail);
      return;
    }
    coach::PlannerReport report;
    report.robot = nb::RobotKey{msg.team == nbmsg::team_t::BLUE ? nb::Team::kBlue
                                                                : nb::Team::kYellow,
                                msg.robot_id};
    report.task_id = msg.task_id;
    report.finished = msg.state == nbmsg::nav_telemetry_t::STATE_FINISH;
    report.goal_m = nb::Vec2(msg.goal_x, msg.goal_y);
    coach_.onPlannerReport(report);
  }

  void onReferee(const nbmsg::referee_state_t& msg) {
    switch (msg.game_state) {
      case nbmsg::referee_state_t::GAME_HALT: coach_.onGameState(coach::GameState::kHalt); break;
      case nbmsg::referee_state_t::GAME_STOP: coach_.onGameState(coach::GameState::kStop); break;
      case nbmsg::referee_state_t::GAME_RUNNING:
        coach_.onGameState(coach::GameState::kRunning);
        break;
      default:
        bus_.report().reject("unknown_game_state",
                             "REFEREE game_state " + std::to_string(msg.game_state));
    }
  }

  void publish(const coach::CoachOutput& out, std::int64_t utime) {
    if (out.setup) {
      nbmsg::sim_control_t control{};
      control.utime = utime;
      control.seq = ++control_seq_;
      control.reset = out.setup->reset;
      control.realism = out.setup->realism;
      for (const auto& placement : out.setup->placements) {
        nbmsg::robot_placement_t p{};
        p.team = teamToWire(placement.robot.team);
        p.id = static_cast<int16_t>(placement.robot.id);
        p.present = true;
        p.x = placement.pose.position_m.x();
        p.y = placement.pose.position_m.y();
        p.theta = placement.pose.theta_rad;
        control.placements.push_back(p);
      }
      control.num_placements = static_cast<int16_t>(control.placements.size());
      control.place_ball = true;
      control.ball_x = out.setup->ball_m.x();
      control.ball_y = out.setup->ball_m.y();
      bus_.publish(node::kChannelSimControl, control);
    }
    for (const auto command : out.referee) {
      nbmsg::referee_command_t msg{};
      msg.utime = utime;
      switch (command) {
        case coach::RefereeCommand::kHalt:
          msg.command = nbmsg::referee_command_t::COMMAND_HALT;
          break;
        case coach::RefereeCommand::kStop:
          msg.command = nbmsg::referee_command_t::COMMAND_STOP;
          break;
        case coach::RefereeCommand::kStart:
          msg.command = nbmsg::referee_command_t::COMMAND_START;
          break;
      }
      bus_.publish(node::kChannelRefereeCommand, msg);
    }
    for (const auto& order : out.orders) {
      nbmsg::nav_task_t msg{};
      msg.utime = utime;
      msg.task_id = order.task_id;
      msg.action = order.cancel ? nbmsg::nav_task_t::ACTION_CANCEL : nbmsg::nav_task_t::ACTION_GO;
      msg.team = teamToWire(order.robot.team);
      msg.robot_id = static_cast<int16_t>(order.robot.id);
      msg.target_x = order.target.position_m.x();
      msg.target_y = order.target.position_m.y();
      msg.target_theta = order.target.theta_rad;
      msg.avoid_defense_areas = order.avoid_defense_areas;
      msg.max_speed = order.max_speed_mps;
      bus_.publish(node::kChannelNavTask, msg);
    }
    for (const auto& event : out.events) {
      nbmsg::task_event_t msg{};
      msg.utime = nb::secondsToUtime(event.time_s);
      msg.task_id = event.task_id;
      msg.event = static_cast<int8_t>(event.kind);
      msg.team = teamToWire(event.robot.team);
      msg.robot_id = static_cast<int16_t>(event.robot.id);
      msg.measured = event.measured;
      msg.target_index = static_cast<int16_t>(event.target_index);
      msg.robot_x = event.robot_m.x();
      msg.robot_y = event.robot_m.y();
      msg.target_x = event.target.position_m.x();
      msg.target_y = event.target.position_m.y();
      msg.target_theta = event.target.theta_rad;
      msg.scenario = coach_.scenario().name;
      msg.detail = event.detail;
      bus_.publish(node::kChannelTaskEvent, msg);
      report(event);
    }
    if (out.done) {
      std::cout << kProgram << ": scenario " << coach_.scenario().name << " done: "
                << coach_.summary().text() << std::endl;
      if (stop_sim_) publishStop(utime);
    }
  }

  void report(const coach::TaskEvent& event) const {
    if (quiet_ || !event.measured) return;
    if (event.kind == coach::TaskEventKind::kStart ||
        event.kind == coach::TaskEventKind::kTargetChange) {
      return;
    }
    std::cout << kProgram << ": t=" << event.time_s << " s task " << event.task_id << " ("
              << coach::robotRefName(event.robot) << ") " << coach::taskEventName(event.kind);
    if (!event.detail.empty()) std::cout << ": " << event.detail;
    std::cout << std::endl;
  }

  void publishStop(std::int64_t utime) {
    nbmsg::sim_control_t control{};
    control.utime = utime;
    control.seq = ++control_seq_;
    control.num_placements = 0;
    control.stop = true;
    bus_.publish(node::kChannelSimControl, control);
  }

  node::Bus& bus_;
  coach::Coach coach_;
  bool stop_sim_;
  bool quiet_;
  bool failed_ = false;
  std::int64_t control_seq_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--check") return checkFiles(argc, argv);
  node::Args args(kProgram,
                  "Plays a scenario in lockstep: places the robots, issues navigation tasks,\n"
                  "moves the obstacle robots and sends the referee schedule.\n"
                  "  navbench-coach --check FILE...   only validates scenario files");
  args.option("scenario", "", "scenario YAML file (scenarios/README.md)");
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("name", "coach", "participant name used in READY and SYNC");
  args.flag("keep-sim", "do not ask the simulator to stop when the scenario is done");
  args.flag("quiet", "do not print one line per ended task");
  args.flag("print-sim-args", "print the simulator options matching the scenario and exit");
  args.option("summary-json", "", "write the task summary to this JSON file");
  args.option("settle-timeout-s", "5", "sim time the placed robots may take to settle, s");
  args.option("realism", "", "override the scenario's realism preset (none or realistic)");
  // The coach draws nothing at random (the scenario holds every target); the run's seed
  // is accepted so that every node takes the same options, and recorded in the summary.
  args.option("seed", "", "the run's seed (recorded in --summary-json)");
  try {
    if (!args.parse(argc, argv)) return 0;
    if (args.str("scenario").empty()) throw std::invalid_argument("--scenario FILE is required");
    coach::Scenario scenario = coach::loadScenario(args.str("scenario"));
    if (!args.str("realism").empty()) {
      if (args.str("realism") != "none" && args.str("realism") != "realistic") {
        throw std::invalid_argument("--realism must be none or realistic, got '" +
                                    args.str("realism") + "'");
      }
      scenario.realism = args.str("realism");
    }
    if (args.on("print-sim-args")) {
      std::cout << simArgs(scenario) << std::endl;
      return 0;
    }
    node::installStopSignals();
    node::Bus bus(kProgram, args.str("lcm-url"));
    coach::CoachConfig config;
    config.settle_timeout_s = args.num("settle-timeout-s");
    CoachNode coach_node(bus, std::move(scenario), config, !args.on("keep-sim"), args.on("quiet"));
    node::LockstepParticipant participant(
        bus, args.str("name"), kVersion, "",
        [&coach_node](const nbmsg::sim_truth_t& truth) { coach_node.onFrameEnd(truth); });
    const int code = coach_node.finish(participant.run());
    coach_node.writeSummary(args.str("summary-json"), args.str("seed"));
    return code;
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
