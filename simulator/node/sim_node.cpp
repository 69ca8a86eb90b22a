// navbench-sim: the simulator process. Converts LCM messages to and from the navbench_sim
// library's types and runs the frame loop, in lockstep (default) or real time.
// Protocol: docs/lockstep.md. Channels: docs/lcm_channels.md.


#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/wire.hpp"
#include "navbench/node/udp_queues.hpp"
#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"
#include "nbmsg/process_status_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/sync_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "nbmsg/team_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace nb = navbench;
namespace sim = navbench::sim;
namespace node = navbench::node;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kProgram = "navbench-sim";
constexpr const char* kVersion = "0.1.0";

enum ExitCode { kOk = 0, kUsage = 1, kDeadlineMissed = 3, kNotReady = 4 };

using node::teamFromWire;
nbmsg::sim_truth_t truthMessage(const sim::WorldState& state) {
  nbmsg::sim_truth_t msg;
  msg.utime = nb::secondsToUtime(state.time_s);
  msg.frame_number = state.frame;
  for (const auto& robot : state.robots) {
    nbmsg::robot_state_t out;
    out.team = node::wireTeam(robot.robot.team);
    out.id = static_cast<int16_t>(robot.robot.id);
    out.x = robot.position_m.x();
    out.y = robot.position_m.y();
    out.theta = robot.theta_rad;
    out.vx = robot.velocity_mps.x();
    out.vy = robot.velocity_mps.y();
    out.omega = robot.omega_radps;
    out.tilt = robot.tilt_rad;
    msg.robots.push_back(out);
  }
  msg.num_robots = static_cast<int16_t>(msg.robots.size());
  msg.ball.x = state.ball.position_m.x();
  msg.ball.y = state.ball.position_m.y();
  msg.ball.z = state.ball.position_m.z();
  msg.ball.vx = state.ball.velocity_mps.x();
  msg.ball.vy = state.ball.velocity_mps.y();
  msg.ball.vz = state.ball.velocity_mps.z();
  return msg;
}

nbmsg::vision_frame_t visionMessage(const sim::VisionFrame& frame, std::int64_t sim_frame) {
  nbmsg::vision_frame_t msg;
  msg.utime = nb::secondsToUtime(frame.sent_time_s);
  msg.capture_utime = nb::secondsToUtime(frame.stamped_capture_time_s);
  msg.frame_number = frame.frame_number;
  msg.sim_frame = sim_frame;
  for (const auto& robot : frame.robots) {
    nbmsg::robot_detection_t out;
    out.team = node::wireTeam(robot.robot.team);
    out.id = static_cast<int16_t>(robot.robot.id);
    out.x = robot.position_m.x();
    out.y = robot.position_m.y();
    out.theta = robot.theta_rad;
    out.confidence = static_cast<float>(robot.confidence);
    msg.robots.push_back(out);
  }
  msg.num_robots = static_cast<int16_t>(msg.robots.size());
  for (const auto& ball : frame.balls) {
    nbmsg::ball_detection_t out;
    out.x = ball.position_m.x();
    out.y = ball.position_m.y();
    out.z = ball.position_m.z();
    out.confidence = static_cast<float>(ball.confidence);
    msg.balls.push_back(out);
  }
  msg.num_balls = static_cast<int16_t>(msg.balls.size());
  return msg;
}

std::string lcmUrl(const node::Args& args) {
  if (!args.str("lcm-url").empty()) return args.str("lcm-url");
  const char* env = std::getenv("LCM_DEFAULT_URL");
  return env != nullptr ? env : "";
}

class SimNode {
 public:
  SimNode(const node::Args& args, sim::WorldConfig config, sim::RealismConfig realism)
      : bus_(kProgram, args.str("lcm-url")),
        world_(config),
        vision_(realism, config.seed ^ 0x9E3779B97F4A7C15ULL),
        lockstep_(!args.on("realtime")),
        participants_(args.list("participants")),
        duration_s_(args.num("duration-s")),
        deadline_(std::chrono::milliseconds(args.integer("deadline-ms"))),
        ready_timeout_(std::chrono::milliseconds(
            static_cast<long long>(args.num("ready-timeout-s") * 1000.0))),
        summary_path_(args.str("summary-json")),
        drops_(node::lcmPortFromUrl(lcmUrl(args))) {
    for (const auto& name : participants_) synced_[name] = -1;
    bus_.subscribe<nbmsg::sync_t>(node::kChannelSync,
                                  [this](const nbmsg::sync_t& msg, const std::string&) {
                                    onSync(msg);
                                  });
    bus_.subscribe<nbmsg::process_status_t>(
        node::kChannelStatus,
        [this](const nbmsg::process_status_t& msg, const std::string&) { onStatus(msg); });
    bus_.subscribe<nbmsg::team_commands_t>(
        "COMMANDS_(BLUE|YELLOW)",
        [this](const nbmsg::team_commands_t& msg, const std::string& channel) {
          onCommands(msg, channel);
        });
    bus_.subscribe<nbmsg::sim_control_t>(
        node::kChannelSimControl,
        [this](const nbmsg::sim_control_t& msg, const std::string&) { onControl(msg); });
  }

  int run() {
    wall_start_ = Clock::now();
    if (lockstep_ && !waitForReady()) return finish(kNotReady, failure_);
    publishStatus(nbmsg::process_status_t::STATE_HEARTBEAT, "running");
    while (bus_.handleFor(0) > 0) {
    }
    auto next_wall_frame = Clock::now();
    while (!node::stopRequested() && !stop_requested_) {
      const sim::WorldState state = world_.state();
      if (duration_s_ > 0.0 && state.time_s >= duration_s_ - 1e-9) break;
      if (auto frame = vision_.observe(state)) {
        bus_.publish(node::kChannelVision, visionMessage(*frame, state.frame));
      }
      // SIM_TRUTH closes the frame: participants sync after it (docs/lockstep.md).
      bus_.publish(node::kChannelTruth, truthMessage(state));
      ++frames_published_;
      if (lockstep_) {
        if (!waitForSyncs(state.frame)) return finish(kDeadlineMissed, failure_);
      } else {
        next_wall_frame += std::chrono::microseconds(
            static_cast<long long>(world_.frameDurationSeconds() * 1e6));
        handleUntil(next_wall_frame);
      }
      if (frames_published_ % 600 == 0) {
        publishStatus(nbmsg::process_status_t::STATE_HEARTBEAT, "running");
      }
      if (stop_requested_) break;
      world_.stepFrame();
    }
    return finish(kOk, node::stopRequested() ? "stop signal" : "done");
  }

 private:
  bool waitForReady() {
    const auto start = Clock::now();
    auto last_announce = start - std::chrono::seconds(1);
    while (ready_.size() < participants_.size()) {
      if (node::stopRequested()) {
        failure_ = "stop signal before all participants were ready";
        return false;
      }
      const auto now = Clock::now();
      if (now - start > ready_timeout_) {
        std::string missing;
        for (const auto& name : participants_) {
          if (!ready_.count(name)) missing += (missing.empty() ? "" : ", ") + name;
        }
        failure_ = "participants not ready after " +
                   std::to_string(ready_timeout_.count()) + " ms: " + missing;
        return false;
      }
      if (now - last_announce > std::chrono::milliseconds(200)) {
        publishStatus(nbmsg::process_status_t::STATE_READY, "waiting for participants");
        last_announce = now;
      }
      bus_.handleFor(20);
    }
    return true;
  }

  bool waitForSyncs(std::int64_t frame) {
    const auto start = Clock::now();
    while (true) {
      bool all = true;
      for (const auto& [name, last] : synced_) all = all && last >= frame;
      if (all) return true;
      if (node::stopRequested() || stop_requested_) return true;
      const auto waited = Clock::now() - start;
      if (waited > deadline_) {
        std::string late;
        for (const auto& [name, last] : synced_) {
          if (last < frame) late += (late.empty() ? "" : ", ") + name;
        }
        failure_ = "participant(s) " + late + " missed the " +
                   std::to_string(deadline_.count()) + " ms deadline for frame " +
                   std::to_string(frame);
        return false;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - waited).count();
      bus_.handleFor(static_cast<int>(std::max<long long>(1, std::min<long long>(left, 100))));
    }
  }

  void handleUntil(Clock::time_point until) {
    while (true) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
      if (left <= 0) return;
      bus_.handleFor(static_cast<int>(left));
    }
  }

  void onSync(const nbmsg::sync_t& msg) {
    const auto it = synced_.find(msg.participant);
    if (it == synced_.end()) {  // not a lockstep participant of this run: counted, ignored
      bus_.report().reject("sync_unknown_participant",
                           "SYNC from '" + msg.participant + "', which is no participant");
      return;
    }
    it->second = std::max(it->second, msg.frame_number);
  }

  void onStatus(const nbmsg::process_status_t& msg) {
    if (msg.state == nbmsg::process_status_t::STATE_READY && synced_.count(msg.participant)) {
      ready_.insert(msg.participant);
    }
  }

  void onCommands(const nbmsg::team_commands_t& msg, const std::string& channel) {
    const auto team = teamFromWire(msg.team);
    const nb::Team channel_team =
        channel == node::kChannelCommandsBlue ? nb::Team::kBlue : nb::Team::kYellow;
    if (!team || *team != channel_team) {
      bus_.report().reject("team_mismatch", channel + " carries team " +
                                                std::to_string(static_cast<int>(msg.team)));
      return;
    }
    for (const auto& in : msg.commands) {
      sim::RobotCommand command;
      command.robot = nb::RobotKey{*team, in.id};
      if (in.frame == nbmsg::robot_command_t::FRAME_ROBOT) {
        command.frame = sim::CommandFrame::kRobot;
      } else if (in.frame != nbmsg::robot_command_t::FRAME_FIELD) {
        bus_.report().reject("bad_frame", channel + " robot " + std::to_string(in.id) +
                                              ": unknown frame " +
                                              std::to_string(static_cast<int>(in.frame)));
        continue;
      }
      command.velocity_mps = nb::Vec2(in.vx, in.vy);
      command.omega_radps = in.omega;
      command.kick_speed_mps = in.kick_speed;
      command.dribble = in.dribble;
      const sim::CommandStatus status = world_.submitCommand(command);
      if (status != sim::CommandStatus::kAccepted) {
        bus_.report().reject(sim::commandStatusName(status),
                             channel + " robot " + std::to_string(in.id) + " (vx=" +
                                 std::to_string(in.vx) + ", vy=" + std::to_string(in.vy) +
                                 ", omega=" + std::to_string(in.omega) + ")");
      }
    }
  }

  void onControl(const nbmsg::sim_control_t& msg) {
    const std::string where = "SIM_CONTROL seq " + std::to_string(msg.seq);
    if (msg.reset) {
      world_.reset();
      vision_.clearHistory();
    }
    if (!msg.realism.empty()) {
      try {
        vision_.setRealism(sim::realismPreset(msg.realism));
      } catch (const std::invalid_argument& error) {
        bus_.report().reject("bad_realism", where + ": " + error.what());
      }
    }
    for (const auto& placement : msg.placements) {
      const auto team = teamFromWire(placement.team);
      if (!team) {
        bus_.report().reject("unknown_team", where + ": team " +
                                                 std::to_string(static_cast<int>(placement.team)));
        continue;
      }
      const nb::RobotKey key{*team, placement.id};
      if (!placement.present) {
        world_.removeRobot(key);
        continue;
      }
      const sim::PlaceStatus status =
          world_.placeRobot(key, nb::Vec2(placement.x, placement.y), placement.theta,
                            nb::Vec2(placement.vx, placement.vy));
      if (status != sim::PlaceStatus::kPlaced) {
        bus_.report().reject(std::string("place:") + sim::placeStatusName(status),
                             where + ": " + nb::teamName(*team) + " robot " +
                                 std::to_string(placement.id) + " at (" +
                                 std::to_string(placement.x) + ", " +
                                 std::to_string(placement.y) + ")");
      }
    }
    if (msg.place_ball) {
      const sim::PlaceStatus status = world_.placeBall(nb::Vec2(msg.ball_x, msg.ball_y),
                                                       nb::Vec2(msg.ball_vx, msg.ball_vy));
      if (status != sim::PlaceStatus::kPlaced) {
        bus_.report().reject(std::string("place_ball:") + sim::placeStatusName(status),
                             where + ": ball at (" + std::to_string(msg.ball_x) + ", " +
                                 std::to_string(msg.ball_y) + ")");
      }
    }
    if (msg.stop) stop_requested_ = true;
  }

  void publishStatus(std::int8_t state, const std::string& detail) {
    bus_.publish(node::kChannelStatus,
                 node::makeStatus(node::kSimulatorName, state, kVersion, "", detail,
                                  nb::secondsToUtime(world_.timeSeconds()), bus_.report()));
  }

  int finish(int code, const std::string& reason) {
    const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
    const double sim_s = world_.timeSeconds();
    publishStatus(code == kOk ? nbmsg::process_status_t::STATE_STOPPING
                              : nbmsg::process_status_t::STATE_FAILED,
                  reason);
    if (code != kOk) std::cerr << kProgram << ": run failed: " << reason << std::endl;
    const std::int64_t drops = drops_.sinceStart();
    if (drops > 0) {
      std::cerr << kProgram << ": warning: the kernel dropped " << drops
                << " datagrams on the bus during the run; the log may be incomplete"
                << std::endl;
    }
    std::cerr << kProgram << ": " << frames_published_ << " frames, " << sim_s << " s sim in "
              << wall_s << " s wall (" << (wall_s > 0 ? sim_s / wall_s : 0.0)
              << "x real time), " << bus_.report().total() << " rejected inputs\n"
              << bus_.report().summary();
    if (!summary_path_.empty()) {
      nlohmann::json summary = {{"exit_code", code},       {"reason", reason},
                                {"frames", frames_published_}, {"sim_time_s", sim_s},
                                {"wall_time_s", wall_s},   {"rejected", bus_.report().counts()},
                                {"bus_drops", drops}};
      std::ofstream(summary_path_) << summary.dump(2) << "\n";
    }
    return code;
  }

  node::Bus bus_;
  sim::World world_;
  sim::VisionModel vision_;
  bool lockstep_;
  std::vector<std::string> participants_;
  double duration_s_;
  std::chrono::milliseconds deadline_;
  std::chrono::milliseconds ready_timeout_;
  std::string summary_path_;
  node::UdpDrops drops_;
  std::map<std::string, std::int64_t> synced_;
  std::set<std::string> ready_;
  bool stop_requested_ = false;
  std::int64_t frames_published_ = 0;
  std::string failure_;
  Clock::time_point wall_start_;
};

}  // namespace

int main(int argc, char** argv) {
  node::Args args(kProgram,
                  "The navbench SSL simulator: ODE physics, noisy delayed 60 Hz vision,\n"
                  "velocity commands with actuation delay. Lockstep by default.");
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("participants", "", "comma-separated lockstep participants to wait for");
  args.flag("realtime", "step on the wall clock instead of lockstep");
  args.option("duration-s", "0", "sim time to run, s (0: until SIM_CONTROL stop or SIGINT)");
  args.option("division", "B", "field division, A or B");
  args.option("realism", "realistic", "vision preset: none or realistic");
  args.option("drive", "force", "robot model: force (controller) or omni (four wheels)");
  args.option("seed", "1", "seed for every random draw");
  args.option("actuation-delay-s", "0.030", "command arrival to motor effect, s of sim time");
  args.option("substeps", "4", "physics steps per 1/60 s frame");
  args.option("vmax", "3.0", "robot speed limit, m/s");
  args.option("accel", "3.0", "robot acceleration limit, m/s^2");
  args.option("brake", "3.0", "robot braking limit, m/s^2");
  args.option("deadline-ms", "5000", "wall-clock time a participant may take per frame");
  args.option("ready-timeout-s", "30", "wall-clock time to wait for every participant's READY");
  args.option("summary-json", "", "write a JSON run summary to this file");
  try {
    if (!args.parse(argc, argv)) return kOk;
    sim::WorldConfig config;
    config.field = nb::FieldGeometry::byDivision(args.str("division"));
    config.drive = sim::parseDriveModel(args.str("drive"));
    config.seed = static_cast<std::uint64_t>(args.integer("seed"));
    config.actuation_delay_s = args.num("actuation-delay-s");
    config.substeps_per_frame = static_cast<int>(args.integer("substeps"));
    config.limits.vmax_mps = args.num("vmax");
    config.limits.accel_mps2 = args.num("accel");
    config.limits.brake_mps2 = args.num("brake");
    const sim::RealismConfig realism = sim::realismPreset(args.str("realism"));
    if (args.integer("deadline-ms") <= 0) {
      throw std::invalid_argument("--deadline-ms must be positive");
    }
    node::installStopSignals();
    SimNode sim_node(args, config, realism);
    return sim_node.run();
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return kUsage;
  }
}
