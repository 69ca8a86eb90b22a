// navbench-ssl-gateway --client: navbench's planners on an external SSL simulator or field.
//   SSL vision (multicast)      -> VISION (LCM), cameras merged, receive-clock time base
//   game controller Referee     -> REFEREE_COMMAND (LCM) when the mapped state changes
//   COMMANDS_BLUE / _YELLOW     -> RobotControl to the simulator's 10301 / 10302
//   SIM_CONTROL                 -> SimulatorCommand to the simulator's 10300; its stop (the
//                                  coach is done) halts every robot seen and ends the run
//   the simulator's answers     -> counted by error code
// The translation is the ssl library's; this file moves bytes between sockets and the bus.

#include <chrono>

#include "lcm_convert.hpp"
#include "modes.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/ssl/decode.hpp"
#include "navbench/ssl/referee.hpp"
#include "navbench/ssl/robot_control.hpp"
#include "navbench/ssl/scene.hpp"
#include "navbench/ssl/sim_control.hpp"
#include "navbench/ssl/udp.hpp"
#include "navbench/ssl/vision_in.hpp"
#include "ssl_gc_referee_message.pb.h"
#include "ssl_vision_wrapper.pb.h"

namespace navbench::ssl::gateway {

namespace {

std::int64_t receiveMicros(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()).count();
}

class ClientMode : public GatewayNode {
 public:
  explicit ClientMode(const Options& options)
      : GatewayNode(options, "client"),
        config_(options.config.client),
        time_(config_.time),
        merger_(config_.merge),
        vision_(UdpSocket::multicastReceiver(config_.vision_address, config_.vision_port,
                                             config_.multicast_interface)),
        referee_(UdpSocket::multicastReceiver(config_.referee_address, config_.referee_port,
                                              config_.multicast_interface)),
        blue_(UdpSocket::bound("0.0.0.0", 0)),
        yellow_(UdpSocket::bound("0.0.0.0", 0)),
        simulator_(UdpSocket::bound("0.0.0.0", 0)),
        blue_to_(udpAddress(config_.simulator_host, config_.blue_port)),
        yellow_to_(udpAddress(config_.simulator_host, config_.yellow_port)),
        simulator_to_(udpAddress(config_.simulator_host, config_.simulator_port)) {
    bus().subscribe<nbmsg::team_commands_t>(
        "COMMANDS_(BLUE|YELLOW)",
        [this](const nbmsg::team_commands_t& msg, const std::string& channel) {
          onCommands(msg, channel == node::kChannelCommandsBlue ? Team::kBlue : Team::kYellow);
        });
    bus().subscribe<nbmsg::sim_control_t>(
        node::kChannelSimControl,
        [this](const nbmsg::sim_control_t& msg, const std::string&) { onSimControl(msg); });
    for (const int fd : bus().fileDescriptors()) {
      watch(fd, [this] {
        woke_ = Clock::now();
        bus().handleFor(0);
      });
    }
    watch(vision_.fd(), [this] { drainVision(); });
    watch(referee_.fd(), [this] { drainReferee(); });
    watch(blue_.fd(), [this] { drainAnswers(blue_, &readRobotControlResponse); });
    watch(yellow_.fd(), [this] { drainAnswers(yellow_, &readRobotControlResponse); });
    watch(simulator_.fd(), [this] { drainAnswers(simulator_, &readSimulatorResponse); });
  }

 private:
  // A frame waiting for its other cameras is published after max_wait_s at the latest.
  int waitMs() const override { return merger_.pending() ? 5 : 100; }

  void tick(Clock::time_point now) override {
    if (!vision_seen_ && config_.vision_timeout_s > 0.0 &&
        now - started_at_ > std::chrono::duration<double>(config_.vision_timeout_s)) {
      fail("no SSL vision on " + config_.vision_address + ":" +
           std::to_string(config_.vision_port) + " within " +
           std::to_string(static_cast<int>(config_.vision_timeout_s)) +
           " s: is the simulator running and sending there?");
      return;
    }
    if (!merger_.pending()) return;  // the first packet, not a tick, sets the time origin
    if (auto frame = merger_.flush(time_.utimeAt(receiveMicros(now)))) publish(*frame);
  }

  void publish(const VisionFrame& frame) {
    scene_.update(frame);
    started(frame.sent_utime);
    bus().publish(node::kChannelVision, lcm_convert::visionMessage(frame));
    count("vision_frames_out");
  }

  void drainVision() {
    while (auto datagram = vision_.receive()) {
      const auto received = Clock::now();
      sslproto::SSL_WrapperPacket packet;
      if (auto bad = decodeInto(packet, datagram->bytes.data(), datagram->bytes.size(), "vision",
                                Strictness::kLenient)) {
        reject({*bad});
        continue;
      }
      count("vision_packets_in");
      vision_seen_ = true;
      if (packet.has_geometry()) count("geometry_packets_in");
      if (!packet.has_detection()) {
        if (!packet.has_geometry()) {
          reject({{"vision:empty",
                   "an SSL_WrapperPacket with neither detection nor geometry "
                   "(another message type?)"}});
        }
        continue;
      }
      std::vector<Problem> problems;
      const std::int64_t utime = time_.utimeAt(receiveMicros(received));
      auto camera = readDetection(packet.detection(), utime, config_.time, problems);
      reject(problems);
      if (!camera) continue;
      for (const VisionFrame& frame : merger_.add(std::move(*camera))) publish(frame);
      timings("vision").add(Clock::now() - received);
    }
  }

  void drainReferee() {
    while (auto datagram = referee_.receive()) {
      const auto received = Clock::now();
      sslproto::Referee referee;
      if (auto bad = decodeInto(referee, datagram->bytes.data(), datagram->bytes.size(), "referee",
                                Strictness::kLenient)) {
        reject({*bad});
        continue;
      }
      count("referee_packets_in");
      if (referee.blue_team_on_positive_half()) {
        // navbench's field frame has blue defending negative x; vision is not mirrored.
        reject({{"referee:blue_on_positive_half",
                 "the game controller puts blue on the positive half; navbench assumes blue "
                 "defends negative x (defense areas and tables will be mirrored)"}});
      }
      if (auto command = follower_.update(referee)) {
        bus().publish(
            node::kChannelRefereeCommand,
            lcm_convert::refereeCommandMessage(*command, time_.utimeAt(receiveMicros(received))));
        count(std::string("referee_commands_out_") + gameCommandName(*command));
      }
    }
  }

  void onCommands(const nbmsg::team_commands_t& msg, Team team) {
    std::vector<Problem> problems;
    auto commands = lcm_convert::teamCommands(msg, team, problems);
    reject(problems);
    if (!commands) return;
    const std::string bytes =
        robotControlFor(*commands, config_.dribbler_speed_rpm).SerializeAsString();
    const bool sent =
        team == Team::kBlue ? blue_.sendTo(blue_to_, bytes) : yellow_.sendTo(yellow_to_, bytes);
    if (!sent) reject({{"robot_control:send_failed", "cannot reach the simulator"}});
    count(std::string("robot_controls_out_") + teamName(team));
    timings("robot_control").add(Clock::now() - woke_);
  }

  void onSimControl(const nbmsg::sim_control_t& msg) {
    std::vector<Problem> problems;
    const SimControl control = lcm_convert::simControl(msg, problems);
    reject(problems);
    if (msg.stop) {
      haltRobots();
      requestStop("SIM_CONTROL stop: the run is over");
      return;
    }
    if (!control.reset && control.robots.empty() && !control.ball) return;
    if (!simulator_.sendTo(simulator_to_,
                           simulatorCommandFor(control, scene_).SerializeAsString())) {
      reject({{"simulator_command:send_failed", "cannot reach " + simulator_to_.str()}});
    }
    count("simulator_commands_out");
  }

  // The external simulator keeps a robot's last command (grSim for a while, a real robot
  // until its radio times out): at the end of the run every robot seen is told to stand.
  void haltRobots() {
    TeamCommands blue{Team::kBlue, {}};
    TeamCommands yellow{Team::kYellow, {}};
    for (const auto& [key, sighting] : scene_.robots()) {
      VelocityCommand stand;
      stand.id = key.id;
      (key.team == Team::kBlue ? blue : yellow).commands.push_back(stand);
    }
    if (!blue.commands.empty()) {
      blue_.sendTo(blue_to_, robotControlFor(blue, config_.dribbler_speed_rpm).SerializeAsString());
    }
    if (!yellow.commands.empty()) {
      yellow_.sendTo(yellow_to_,
                     robotControlFor(yellow, config_.dribbler_speed_rpm).SerializeAsString());
    }
    count("robots_halted_at_stop",
          static_cast<std::int64_t>(blue.commands.size() + yellow.commands.size()));
  }

  void drainAnswers(const UdpSocket& socket,
                    std::vector<Problem> (*read)(const void*, std::size_t)) {
    while (auto datagram = socket.receive()) {
      reject(read(datagram->bytes.data(), datagram->bytes.size()));
      count("simulator_answers_in");
    }
  }

  ClientConfig config_;
  TimeBase time_;
  CameraMerger merger_;
  Scene scene_;
  RefereeFollower follower_;
  UdpSocket vision_;
  UdpSocket referee_;
  UdpSocket blue_;
  UdpSocket yellow_;
  UdpSocket simulator_;
  UdpAddress blue_to_;
  UdpAddress yellow_to_;
  UdpAddress simulator_to_;
  Clock::time_point woke_ = Clock::now();
  Clock::time_point started_at_ = Clock::now();
  bool vision_seen_ = false;
};

}  // namespace

int runClient(const Options& options) {
  ClientMode mode(options);
  return mode.run();
}

}  // namespace navbench::ssl::gateway
