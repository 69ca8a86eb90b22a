// navbench-ssl-probe --client: stands in for an external SSL simulator and game controller
// (it sends SSL vision and Referee packets, receives RobotControl / SimulatorCommand) and
// for navbench's planners (it publishes COMMANDS and SIM_CONTROL).
//   vision:        SSL detection sent -> VISION received
//   robot control: COMMANDS_BLUE published -> RobotControl received

#include <cmath>
#include <iostream>
#include <map>
#include <optional>

#include "navbench/node/lockstep.hpp"
#include "navbench/ssl/udp.hpp"
#include "nbmsg/referee_command_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "nbmsg/team_t.hpp"
#include "nbmsg/vision_frame_t.hpp"
#include "probe.hpp"
#include "ssl_gc_referee_message.pb.h"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_control.pb.h"
#include "ssl_simulation_robot_feedback.pb.h"
#include "ssl_vision_wrapper.pb.h"

namespace navbench::ssl::probe {

namespace {

constexpr auto kAnswerWait = std::chrono::milliseconds(500);

sslproto::SSL_WrapperPacket detection(int k) {
  sslproto::SSL_WrapperPacket packet;
  auto* d = packet.mutable_detection();
  d->set_frame_number(static_cast<std::uint32_t>(k));
  d->set_t_capture(1700000000.0 + k / 60.0);
  d->set_t_sent(d->t_capture() + 0.02);
  d->set_camera_id(0);
  auto* r = d->add_robots_blue();
  r->set_confidence(1.0F);
  r->set_robot_id(0);
  r->set_x(-1500.0F);
  r->set_y(static_cast<float>(k));  // k mm: the frame's mark in VISION
  r->set_orientation(0.5F);
  r->set_pixel_x(0.0F);
  r->set_pixel_y(0.0F);
  return packet;
}

sslproto::Referee referee(sslproto::Referee::Command command, std::uint32_t counter) {
  sslproto::Referee r;
  r.set_packet_timestamp(1700000000000000ULL);
  r.set_stage(sslproto::Referee::NORMAL_FIRST_HALF);
  r.set_command(command);
  r.set_command_counter(counter);
  r.set_command_timestamp(1700000000000000ULL);
  for (auto* team : {r.mutable_yellow(), r.mutable_blue()}) {
    team->set_name("t");
    for (auto set :
         {&sslproto::Referee::TeamInfo::set_score, &sslproto::Referee::TeamInfo::set_red_cards,
          &sslproto::Referee::TeamInfo::set_yellow_cards,
          &sslproto::Referee::TeamInfo::set_timeouts,
          &sslproto::Referee::TeamInfo::set_timeout_time,
          &sslproto::Referee::TeamInfo::set_goalkeeper}) {
      (team->*set)(0);
    }
  }
  return r;
}

class ClientProbe {
 public:
  explicit ClientProbe(const Options& o)
      : o_(o),
        loop_(o.lcm_url),
        sender_(UdpSocket::multicastSender(0, "")),
        blue_(UdpSocket::bound("0.0.0.0", o.blue_port)),
        simulator_(UdpSocket::bound("0.0.0.0", o.simulator_port)),
        vision_to_(udpAddress(o.vision_address, o.vision_port)),
        referee_to_(udpAddress(o.referee_address, o.referee_port)) {
    loop_.followGateway(o.gateway_name);
    loop_.bus().subscribe<nbmsg::vision_frame_t>(
        node::kChannelVision, [this](const nbmsg::vision_frame_t& msg, const std::string&) {
          last_vision_ = msg;
          ++visions_;
          if (msg.num_robots == 1) {
            lap("vision: SSL packet in -> VISION out", std::lround(msg.robots[0].y * 1000.0),
                vision_sent_);
          }
        });
    loop_.bus().subscribe<nbmsg::referee_command_t>(
        node::kChannelRefereeCommand,
        [this](const nbmsg::referee_command_t& msg, const std::string&) {
          commands_.push_back(msg.command);
        });
    loop_.watch(blue_.fd(), [this] { drainBlue(); });
    loop_.watch(simulator_.fd(), [this] {
      while (auto d = simulator_.receive()) {
        sslproto::SimulatorCommand c;
        if (c.ParseFromString(d->bytes)) last_simulator_command_ = c;
      }
    });
  }

  int run() {
    checks_.expect(
        loop_.until([this] { return loop_.gatewayPid() != 0; }, std::chrono::seconds(10)),
        "the gateway announces itself on PROCESS_STATUS");
    if (loop_.gatewayPid() == 0) return 1;
    visionPhase();
    commandPhase();
    if (o_.check) checkRest();
    report_.print(o_.json);
    return checks_.failures() == 0 ? 0 : 1;
  }

 private:
  void lap(const std::string& path, std::int64_t k,
           std::map<std::int64_t, Clock::time_point>& sent) {
    const auto it = sent.find(k);
    if (it != sent.end()) report_.latencies[path].add(Clock::now() - it->second);
  }

  void drainBlue() {
    while (auto d = blue_.receive()) {
      sslproto::RobotControl control;
      if (!control.ParseFromString(d->bytes) || control.robot_commands_size() != 1) continue;
      last_control_ = control;
      const auto& c = control.robot_commands(0);
      if (c.move_command().has_global_velocity()) {
        lap("robot control: COMMANDS in -> UDP out",
            std::lround(c.move_command().global_velocity().x() * 1000.0) - 1, command_sent_);
      }
      // Answer as a simulator would, with one error, which the gateway must count.
      sslproto::RobotControlResponse answer;
      answer.add_errors()->set_code("PROBE_SAYS_HI");
      blue_.sendTo(d->from, answer.SerializeAsString());
    }
  }

  void visionPhase() {
    const auto period = std::chrono::duration<double>(1.0 / o_.rate_hz);
    const double cpu_before = processCpuSeconds(loop_.gatewayPid());
    auto next = Clock::now();
    for (int k = 0; k < o_.frames; ++k) {
      vision_sent_[k] = Clock::now();
      sender_.sendTo(vision_to_, detection(k).SerializeAsString());
      const int want = k + 1;
      loop_.until([&] { return visions_ >= want; }, kAnswerWait);
      next += std::chrono::duration_cast<Clock::duration>(period);
      loop_.until([] { return false; },
                  std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()));
    }
    report_.gateway_cpu_s = processCpuSeconds(loop_.gatewayPid()) - cpu_before;
    report_.simulated_s = o_.frames / o_.rate_hz;
    checks_.expect(visions_ == o_.frames, "every SSL detection became a VISION frame (" +
                                              std::to_string(visions_) + " of " +
                                              std::to_string(o_.frames) + ")");
    if (last_vision_) {
      checks_.expect(last_vision_->utime - last_vision_->capture_utime == 20000,
                     "capture_utime = utime - (t_sent - t_capture)");
      checks_.expect(std::abs(last_vision_->robots[0].x + 1.5) < 1e-6, "blue 0 at x = -1.5 m");
    }
  }

  void commandPhase() {
    const int n = std::min(o_.frames, 300);
    for (int k = 0; k < n; ++k) {
      nbmsg::team_commands_t msg;
      msg.utime = 1000000 + k;
      msg.team = nbmsg::team_t::BLUE;
      msg.vision_frame = k;
      nbmsg::robot_command_t c{};
      c.id = 0;
      c.frame = nbmsg::robot_command_t::FRAME_FIELD;
      c.vx = 0.001 * (k + 1);
      msg.commands.push_back(c);
      msg.num_commands = 1;
      command_sent_[k] = Clock::now();
      loop_.bus().publish(node::kChannelCommandsBlue, msg);
      loop_.until(
          [&] {
            return last_control_ &&
                   std::lround(
                       last_control_->robot_commands(0).move_command().global_velocity().x() *
                       1000.0) == k + 1;
          },
          kAnswerWait);
      loop_.until([] { return false; },
                  std::chrono::milliseconds(static_cast<int>(1000.0 / o_.rate_hz)));
    }
    checks_.expect(report_.latencies["robot control: COMMANDS in -> UDP out"].count() ==
                       static_cast<std::size_t>(n),
                   "every COMMANDS_BLUE became a RobotControl");
  }

  void checkRest() {
    std::uint32_t counter = 0;
    for (auto command :
         {sslproto::Referee::HALT, sslproto::Referee::HALT, sslproto::Referee::STOP,
          sslproto::Referee::PREPARE_KICKOFF_BLUE, sslproto::Referee::NORMAL_START}) {
      sender_.sendTo(referee_to_, referee(command, ++counter).SerializeAsString());
      loop_.until([] { return false; }, std::chrono::milliseconds(20));
    }
    loop_.until([this] { return commands_.size() >= 3; }, kAnswerWait);
    checks_.expect(commands_ == std::vector<std::int8_t>{nbmsg::referee_command_t::COMMAND_HALT,
                                                         nbmsg::referee_command_t::COMMAND_STOP,
                                                         nbmsg::referee_command_t::COMMAND_START},
                   "Referee HALT, HALT, STOP, PREPARE_KICKOFF, NORMAL_START -> HALT, STOP, START");
    nbmsg::sim_control_t control{};
    nbmsg::robot_placement_t p{};
    p.team = nbmsg::team_t::YELLOW;
    p.id = 2;
    p.present = true;
    p.x = 1.0;
    p.y = -1.0;
    control.placements.push_back(p);
    control.num_placements = 1;
    loop_.bus().publish(node::kChannelSimControl, control);
    checks_.expect(loop_.until([this] { return last_simulator_command_.has_value(); }, kAnswerWait),
                   "SIM_CONTROL became a SimulatorCommand");
    if (last_simulator_command_) {
      const auto& t = last_simulator_command_->control().teleport_robot();
      checks_.expect(t.size() == 1 && t[0].id().team() == sslproto::YELLOW && t[0].x() == 1.0F,
                     "the teleport carries yellow 2 at x = 1 m");
    }
    // Hostile vision; the gateway must go on.
    sender_.sendTo(vision_to_, "\xde\xad\xbe\xef\xff\xff\xff\xff\xff");
    auto bad = detection(o_.frames);
    bad.mutable_detection()->mutable_robots_blue(0)->set_x(std::nanf(""));
    sender_.sendTo(vision_to_, bad.SerializeAsString());
    const int before = visions_;
    vision_sent_[o_.frames + 1] = Clock::now();
    sender_.sendTo(vision_to_, detection(o_.frames + 1).SerializeAsString());
    checks_.expect(loop_.until([&] { return visions_ > before; }, kAnswerWait),
                   "the gateway still publishes VISION after hostile vision");
  }

  Options o_;
  Loop loop_;
  Checks checks_;
  Report report_;
  UdpSocket sender_;
  UdpSocket blue_;
  UdpSocket simulator_;
  UdpAddress vision_to_;
  UdpAddress referee_to_;
  std::map<std::int64_t, Clock::time_point> vision_sent_;
  std::map<std::int64_t, Clock::time_point> command_sent_;
  int visions_ = 0;
  std::optional<nbmsg::vision_frame_t> last_vision_;
  std::optional<sslproto::RobotControl> last_control_;
  std::optional<sslproto::SimulatorCommand> last_simulator_command_;
  std::vector<std::int8_t> commands_;
};

}  // namespace

int runClientProbe(const Options& options) {
  ClientProbe probe(options);
  return probe.run();
}

}  // namespace navbench::ssl::probe
