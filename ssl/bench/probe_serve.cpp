// navbench-ssl-probe --serve: stands in for navbench-sim (it publishes VISION) and for a team
// AI (it listens to the SSL vision and sends RobotControl / SimulatorCommand).
//   vision:        VISION published -> SSL detection received (and, for comparison, the
//                  same VISION received back on the bus: one direct hop)
//   robot control: RobotControl sent -> COMMANDS_BLUE received

#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include "navbench/node/lockstep.hpp"
#include "navbench/ssl/udp.hpp"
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

nbmsg::vision_frame_t visionFrame(int k) {
  nbmsg::vision_frame_t f;
  f.frame_number = k;
  f.sim_frame = k;
  f.utime = 1000000 + static_cast<std::int64_t>(k) * 16667;
  f.capture_utime = f.utime - 35000;
  for (int team = 0; team < 2; ++team) {
    for (int id = 0; id < 6; ++id) {
      nbmsg::robot_detection_t r;
      r.team = team == 0 ? nbmsg::team_t::BLUE : nbmsg::team_t::YELLOW;
      r.id = static_cast<std::int16_t>(id);
      r.x = (team == 0 ? -1.0 : 1.0) * (0.5 + 0.5 * id);
      r.y = 1.0 + 0.001 * k;
      r.theta = 0.25;
      r.confidence = 1.0F;
      f.robots.push_back(r);
    }
  }
  f.num_robots = static_cast<std::int16_t>(f.robots.size());
  nbmsg::ball_detection_t ball{};
  ball.x = 0.25;
  ball.confidence = 1.0F;
  f.balls.push_back(ball);
  f.num_balls = 1;
  return f;
}

sslproto::RobotControl globalVelocity(std::uint32_t id, float x, float y, float angular) {
  sslproto::RobotControl control;
  auto* c = control.add_robot_commands();
  c->set_id(id);
  auto* g = c->mutable_move_command()->mutable_global_velocity();
  g->set_x(x);
  g->set_y(y);
  g->set_angular(angular);
  return control;
}

class ServeProbe {
 public:
  explicit ServeProbe(const Options& o)
      : o_(o),
        loop_(o.lcm_url),
        vision_(UdpSocket::multicastReceiver(o.vision_address, o.vision_port, "")),
        control_(UdpSocket::bound("0.0.0.0", 0)),
        simulator_(UdpSocket::bound("0.0.0.0", 0)),
        blue_to_(udpAddress(o.control_host, o.blue_port)),
        simulator_to_(udpAddress(o.control_host, o.simulator_port)) {
    loop_.followGateway(o.gateway_name);
    loop_.bus().subscribe<nbmsg::vision_frame_t>(
        node::kChannelVision, [this](const nbmsg::vision_frame_t& msg, const std::string&) {
          lap("vision: one direct LCM hop", msg.frame_number);
        });
    loop_.bus().subscribe<nbmsg::team_commands_t>(
        node::kChannelCommandsBlue, [this](const nbmsg::team_commands_t& msg, const std::string&) {
          last_commands_ = msg;
          if (msg.num_commands == 1) {
            lap("robot control: UDP in -> COMMANDS out",
                std::lround(msg.commands[0].vx * 1000.0) - 1, &control_sent_);
          }
        });
    loop_.bus().subscribe<nbmsg::sim_control_t>(
        node::kChannelSimControl,
        [this](const nbmsg::sim_control_t& msg, const std::string&) { last_sim_control_ = msg; });
    loop_.watch(vision_.fd(), [this] { drainVision(); });
    loop_.watch(control_.fd(), [this] { drain(control_, last_control_answer_); });
    loop_.watch(simulator_.fd(), [this] { drain(simulator_, last_simulator_answer_); });
  }

  int run() {
    checks_.expect(
        loop_.until([this] { return loop_.gatewayPid() != 0; }, std::chrono::seconds(10)),
        "the gateway announces itself on PROCESS_STATUS");
    if (loop_.gatewayPid() == 0) return 1;
    visionPhase();
    controlPhase();
    if (o_.check) checkAnswers();
    report_.print(o_.json);
    return checks_.failures() == 0 ? 0 : 1;
  }

 private:
  void lap(const std::string& path, std::int64_t k,
           std::map<std::int64_t, Clock::time_point>* sent = nullptr) {
    auto& from = sent ? *sent : vision_sent_;
    const auto it = from.find(k);
    if (it == from.end()) return;
    report_.latencies[path].add(Clock::now() - it->second);
  }

  void drainVision() {
    while (auto datagram = vision_.receive()) {
      sslproto::SSL_WrapperPacket packet;
      if (!packet.ParseFromString(datagram->bytes)) continue;
      if (packet.has_geometry()) geometry_seen_ = true;
      if (!packet.has_detection()) continue;
      last_detection_ = packet.detection();
      lap("vision: LCM in -> SSL packet out", packet.detection().frame_number());
      ++detections_;
    }
  }

  template <class Answer>
  void drain(const UdpSocket& socket, std::optional<Answer>& last) {
    while (auto datagram = socket.receive()) {
      Answer answer;
      if (answer.ParseFromString(datagram->bytes)) last = answer;
    }
  }

  void visionPhase() {
    const auto period = std::chrono::duration<double>(1.0 / o_.rate_hz);
    const double cpu_before = processCpuSeconds(loop_.gatewayPid());
    auto next = Clock::now();
    for (int k = 0; k < o_.frames; ++k) {
      vision_sent_[k] = Clock::now();
      loop_.bus().publish(node::kChannelVision, visionFrame(k));
      const int want = k + 1;
      loop_.until([&] { return detections_ >= want; }, kAnswerWait);
      next += std::chrono::duration_cast<Clock::duration>(period);
      loop_.until([] { return false; },
                  std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()));
    }
    report_.gateway_cpu_s = processCpuSeconds(loop_.gatewayPid()) - cpu_before;
    report_.simulated_s = o_.frames / o_.rate_hz;
    checks_.expect(detections_ == o_.frames, "every VISION frame became an SSL detection (" +
                                                 std::to_string(detections_) + " of " +
                                                 std::to_string(o_.frames) + ")");
  }

  void controlPhase() {
    const int n = std::min(o_.frames, 300);
    const auto period = std::chrono::duration<double>(1.0 / o_.rate_hz);
    for (int k = 0; k < n; ++k) {
      const float vx = 0.001F * static_cast<float>(k + 1);
      control_sent_[k] = Clock::now();
      control_.sendTo(blue_to_, globalVelocity(1, vx, 0.0F, 0.0F).SerializeAsString());
      loop_.until(
          [&] {
            return last_commands_ && std::lround(last_commands_->commands[0].vx * 1000.0) == k + 1;
          },
          kAnswerWait);
      loop_.until([] { return false; },
                  std::chrono::duration_cast<std::chrono::milliseconds>(period));
    }
    checks_.expect(report_.latencies["robot control: UDP in -> COMMANDS out"].count() ==
                       static_cast<std::size_t>(n),
                   "every RobotControl became COMMANDS_BLUE");
  }

  // Sends `bytes` to `to` and returns the answer's error codes.
  template <class Answer>
  std::vector<std::string> ask(const UdpSocket& socket, const UdpAddress& to,
                               const std::string& bytes, std::optional<Answer>& last) {
    last.reset();
    socket.sendTo(to, bytes);
    loop_.until([&] { return last.has_value(); }, kAnswerWait);
    std::vector<std::string> codes;
    if (last) {
      for (const auto& e : last->errors()) codes.push_back(e.code());
    }
    return codes;
  }

  void expectCode(const std::vector<std::string>& codes, const std::string& code,
                  const std::string& what) {
    checks_.expect(std::find(codes.begin(), codes.end(), code) != codes.end(),
                   what + " is answered with " + code);
  }

  void checkAnswers();

  Options o_;
  Loop loop_;
  Checks checks_;
  Report report_;
  UdpSocket vision_;
  UdpSocket control_;
  UdpSocket simulator_;
  UdpAddress blue_to_;
  UdpAddress simulator_to_;
  std::map<std::int64_t, Clock::time_point> vision_sent_;
  std::map<std::int64_t, Clock::time_point> control_sent_;
  int detections_ = 0;
  bool geometry_seen_ = false;
  std::optional<sslproto::SSL_DetectionFrame> last_detection_;
  std::optional<nbmsg::team_commands_t> last_commands_;
  std::optional<nbmsg::sim_control_t> last_sim_control_;
  std::optional<sslproto::RobotControlResponse> last_control_answer_;
  std::optional<sslproto::SimulatorResponse> last_simulator_answer_;
};

void ServeProbe::checkAnswers() {
  checks_.expect(loop_.until([this] { return geometry_seen_; }, std::chrono::milliseconds(1500)),
                 "a geometry packet within 1.5 s");
  if (last_detection_) {
    const auto& d = *last_detection_;
    checks_.expect(d.robots_blue_size() == 6 && d.robots_yellow_size() == 6, "12 robots seen");
    checks_.expect(d.robots_blue_size() > 1 && std::abs(d.robots_blue(1).x() + 1000.0F) < 0.01F,
                   "blue 1 at x = -1000 mm");
    checks_.expect(std::abs(d.t_sent() - d.t_capture() - 0.035) < 1e-6,
                   "t_sent - t_capture = 35 ms");
  }
  ask(control_, blue_to_, globalVelocity(1, 0.5F, 0.0F, 0.0F).SerializeAsString(),
      last_control_answer_);
  checks_.expect(last_control_answer_ && last_control_answer_->feedback_size() == 1 &&
                     last_control_answer_->feedback(0).id() == 1,
                 "RobotControlResponse carries feedback for robot 1");
  const float nan = std::nanf("");
  sslproto::Referee referee;
  referee.set_packet_timestamp(1);
  const std::string good = globalVelocity(1, 1.0F, 0.0F, 0.0F).SerializeAsString();
  const std::pair<std::string, std::string> hostile[] = {
      {"\xde\xad\xbe\xef\xff\xff\xff\xff\xff", "UNDECODABLE"},
      {referee.SerializePartialAsString(), "WRONG_TYPE"},
      {good.substr(0, good.size() - 2), "UNDECODABLE"},
      {globalVelocity(9, 1.0F, 0.0F, 0.0F).SerializeAsString(), "UNKNOWN_ROBOT"},
      {globalVelocity(1, nan, 0.0F, 0.0F).SerializeAsString(), "NOT_FINITE"},
      {globalVelocity(1, 1e9F, 0.0F, 0.0F).SerializeAsString(), "TOO_FAST"}};
  for (const auto& [bytes, code] : hostile) {
    expectCode(ask(control_, blue_to_, bytes, last_control_answer_), code,
               "a hostile RobotControl");
  }
  sslproto::SimulatorCommand teleport;
  auto* t = teleport.mutable_control()->add_teleport_robot();
  t->mutable_id()->set_id(2);
  t->mutable_id()->set_team(sslproto::BLUE);
  t->set_x(1.0F);
  t->set_y(1.0F);
  last_sim_control_.reset();
  const auto codes =
      ask(simulator_, simulator_to_, teleport.SerializeAsString(), last_simulator_answer_);
  checks_.expect(codes.empty(), "a good teleport is answered without errors");
  loop_.until([this] { return last_sim_control_.has_value(); }, kAnswerWait);
  checks_.expect(last_sim_control_ && last_sim_control_->num_placements == 1 &&
                     std::abs(last_sim_control_->placements[0].x - 1.0) < 1e-6,
                 "the teleport became a SIM_CONTROL placement");
  t->set_x(50.0F);
  expectCode(ask(simulator_, simulator_to_, teleport.SerializeAsString(), last_simulator_answer_),
             "OUTSIDE_FIELD", "a teleport outside the field");
  expectCode(ask(simulator_, simulator_to_, std::string("\x0a\xff\x01", 3), last_simulator_answer_),
             "UNDECODABLE", "random bytes on the simulator port");
  // The gateway goes on after all that.
  last_commands_.reset();
  control_.sendTo(blue_to_, good);
  checks_.expect(loop_.until([this] { return last_commands_.has_value(); }, kAnswerWait),
                 "the gateway still answers after hostile input");
}

}  // namespace

int runServeProbe(const Options& options) {
  ServeProbe probe(options);
  return probe.run();
}

}  // namespace navbench::ssl::probe
