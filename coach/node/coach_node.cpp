// navbench-coach: plays a scenario file in lockstep (the thesis's TesterCoach). Converts
// SIM_TRUTH, NAV_TELEMETRY and REFEREE into navbench::coach inputs, runs one Coach step per
// frame, and publishes what it returns: SIM_CONTROL (setup, and stop at the end),
// NAV_TASK, REFEREE_COMMAND and TASK_EVENT. `--check FILE...` only validates scenarios.
// On an external simulator (--tick vision) the frames and the robots come from VISION
// (vision_observations.hpp). The conversions are in coach_messages.cpp, the command line
// in coach_cli.cpp.

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "coach_cli.hpp"
#include "coach_messages.hpp"
#include "navbench/coach/coach.hpp"
#include "navbench/coach/scenario.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/next_frame_queue.hpp"
#include "navbench/node/param_options.hpp"
#include "navbench/node/validate.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "vision_observations.hpp"

namespace nb = navbench;
namespace coach = navbench::coach;
namespace coachnode = navbench::coachnode;
namespace node = navbench::node;

namespace {

constexpr const char* kProgram = "navbench-coach";
constexpr const char* kVersion = "0.1.0";
// exit code when the simulator stopped before the scenario was done
constexpr int kIncomplete = 4;
constexpr int kSetupFailed = 5;

class CoachNode {
 public:
  CoachNode(node::Bus& bus, coach::Scenario scenario, const coach::CoachConfig& config,
            bool stop_sim, bool quiet, node::TickKind tick)
      : bus_(bus), coach_(std::move(scenario), config), stop_sim_(stop_sim), quiet_(quiet) {
    if (tick == node::TickKind::kVision) {
      bus_.subscribe<nbmsg::vision_frame_t>(
          node::kChannelVision, [this](const nbmsg::vision_frame_t& msg, const std::string&) {
            if (auto problem = node::checkVision(msg)) {
              bus_.report().reject("vision_" + problem->kind, problem->detail);
              return;
            }
            vision_.add(msg);
          });
    }
    bus_.subscribe<nbmsg::nav_telemetry_batch_t>(
        node::kChannelNavTelemetry, [this](const nbmsg::nav_telemetry_batch_t& msg,
                                           const std::string&) { pending_.push(msg.utime, msg); });
    bus_.subscribe<nbmsg::referee_state_t>(
        node::kChannelReferee, [this](const nbmsg::referee_state_t& msg, const std::string&) {
          pending_.push(msg.utime, msg);
        });
  }

  // SIM_TRUTH(k) closes frame k with the true robots; a VISION tick with the robots seen.
  void onFrameEnd(const node::FrameTick& tick) {
    applyPending(tick.utime);
    if (failed_ || coach_.done()) return;
    coach::CoachOutput out;
    try {
      out = coach_.step(nb::utimeToSeconds(tick.utime),
                        tick.truth != nullptr ? coachnode::observationsFrom(*tick.truth)
                                              : vision_.at(tick.utime));
    } catch (const coach::CoachFailure& error) {
      std::cerr << kProgram << ": error: " << error.what() << std::endl;
      failed_ = true;
      bus_.publish(node::kChannelSimControl, coachnode::stopMessage(tick.utime, ++control_seq_));
      return;
    }
    publish(out, tick.utime);
  }

  int finish(int run_code) const {
    if (failed_) return kSetupFailed;
    if (!coach_.done()) {
      std::cerr << kProgram << ": the simulator stopped before the scenario was done: "
                << coach_.summary().text() << std::endl;
      return kIncomplete;
    }
    return run_code;
  }

  void writeSummary(const std::string& path, const std::string& seed) const {
    if (path.empty()) return;
    const coach::CoachSummary& s = coach_.summary();
    nlohmann::json json = {{"scenario", coach_.scenario().name},
                           {"done", coach_.done()},
                           {"total", s.total},
                           {"finished", s.finished},
                           {"timed_out", s.timed_out},
                           {"halt_cut", s.halt_cut},
                           {"cancelled", s.cancelled}};
    if (!seed.empty()) json["run_seed"] = seed;
    std::ofstream(path) << json.dump(2) << "\n";
  }

 private:
  // Telemetry and game states from other participants count from the frame after the one
  // they were sent in. In lockstep a message sent during frame k can reach this process
  // before or after it handles frame k; deferring it to frame k+1 removes that race, so the
  // same scenario and seed give the same run (and the same log). One queue for both kinds
  // keeps their arrival order.
  using Input = std::variant<nbmsg::nav_telemetry_batch_t, nbmsg::referee_state_t>;

  void applyPending(std::int64_t frame_utime) {
    for (const Input& input : pending_.takeDue(frame_utime)) {
      if (const auto* batch = std::get_if<nbmsg::nav_telemetry_batch_t>(&input)) {
        if (auto problem = node::checkTelemetry(*batch)) {
          bus_.report().reject(problem->kind, problem->detail);
        } else {
          for (const auto& robot : batch->robots) {
            coach_.onPlannerReport(coachnode::reportFrom(robot));
          }
        }
      } else {
        const auto& referee = std::get<nbmsg::referee_state_t>(input);
        if (const auto state = coachnode::gameStateFrom(referee.game_state)) {
          coach_.onGameState(*state);
        } else {
          bus_.report().reject("unknown_game_state",
                               "REFEREE game_state " + std::to_string(referee.game_state));
        }
      }
    }
  }

  void publish(const coach::CoachOutput& out, std::int64_t utime) {
    if (out.setup) {
      bus_.publish(node::kChannelSimControl,
                   coachnode::setupMessage(*out.setup, utime, ++control_seq_));
    }
    for (const auto command : out.referee) {
      bus_.publish(node::kChannelRefereeCommand, coachnode::refereeMessage(command, utime));
    }
    for (const auto& order : out.orders) {
      bus_.publish(node::kChannelNavTask, coachnode::navTaskMessage(order, utime));
    }
    for (const auto& event : out.events) {
      bus_.publish(node::kChannelTaskEvent,
                   coachnode::taskEventMessage(event, coach_.scenario().name));
      report(event);
    }
    if (out.done) {
      std::cout << kProgram << ": scenario " << coach_.scenario().name
                << " done: " << coach_.summary().text() << std::endl;
      if (stop_sim_) {
        bus_.publish(node::kChannelSimControl, coachnode::stopMessage(utime, ++control_seq_));
      }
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

  node::Bus& bus_;
  coach::Coach coach_;
  node::NextFrameQueue<Input> pending_;
  coachnode::VisionObservations vision_;
  bool stop_sim_;
  bool quiet_;
  bool failed_ = false;
  std::int64_t control_seq_ = 0;
};

int run(const node::Args& args, coach::Scenario scenario) {
  node::installStopSignals();
  node::Bus bus(kProgram, args.str("lcm-url"));
  coach::CoachConfig config;
  config.settle_timeout_s = args.num("settle-timeout-s");
  config.finish_on_arrival = args.on("finish-on-arrival");
  const std::string config_hash = scenario.config_hash;
  const node::TickSource tick_source = node::tickSource(args);
  CoachNode coach_node(bus, std::move(scenario), config, !args.on("keep-sim"), args.on("quiet"),
                       tick_source.kind);
  node::LockstepParticipant participant(
      bus, args.str("name"), kVersion, config_hash, tick_source,
      [&coach_node](const node::FrameTick& tick) { coach_node.onFrameEnd(tick); });
  const int code = coach_node.finish(participant.run());
  coach_node.writeSummary(args.str("summary-json"), args.str("seed"));
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--check") {
    return coachnode::checkFiles(std::vector<std::string>(argv + 2, argv + argc), std::cout,
                                 std::cerr);
  }
  node::Args args(kProgram,
                  "Plays a scenario in lockstep: places the robots, issues navigation tasks,\n"
                  "moves the obstacle robots and sends the referee schedule.\n"
                  "  navbench-coach --check FILE...   only validates scenario files\n"
                  "--params / --set override the scenario's fields for this run;\n"
                  "--print-defaults documents every field of the scenario format.");
  coachnode::declareCoachOptions(args);
  try {
    if (!args.parse(argc, argv)) return 0;
    if (node::printDefaultsRequested(args)) {
      std::cout << "# the scenario format (scenarios/README.md): every field, its doc and "
                   "default\n"
                << coach::scenarioFieldsYaml();
      return 0;
    }
    coach::Scenario scenario = coachnode::scenarioFrom(args);
    if (args.on("print-sim-args")) {
      std::cout << coachnode::simArgs(scenario) << std::endl;
      return 0;
    }
    return run(args, std::move(scenario));
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
