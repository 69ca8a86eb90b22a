// navbench-ssl-gateway --serve: navbench-sim (real time) as an SSL simulator.
//   VISION (LCM)              -> SSL_WrapperPacket detections, multicast (vision port)
//   every geometry_period_s   -> SSL_WrapperPacket geometry, multicast
//   RobotControl (UDP 10301/2)-> COMMANDS_BLUE / COMMANDS_YELLOW (LCM); RobotControlResponse
//   SimulatorCommand (10300)  -> SIM_CONTROL (LCM); SimulatorResponse
//   NAV_TASK + TASK_EVENT     -> NavbenchTaskList (10050): the coach's running tasks, for a
//                                team AI playing a scenario (on a change and every period_s)
// The translation is the ssl library's; this file moves bytes between sockets and the bus.

#include <chrono>

#include "lcm_convert.hpp"
#include "modes.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/validate.hpp"
#include "navbench/ssl/robot_control.hpp"
#include "navbench/ssl/scene.hpp"
#include "navbench/ssl/sim_control.hpp"
#include "navbench/ssl/task_out.hpp"
#include "navbench/ssl/udp.hpp"
#include "navbench/ssl/vision_out.hpp"
#include "nbmsg/nav_task_t.hpp"
#include "nbmsg/task_event_t.hpp"

namespace navbench::ssl::gateway {

namespace {

double unixNowSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

class ServeMode : public GatewayNode {
 public:
  explicit ServeMode(const Options& options)
      : GatewayNode(options, "serve"),
        config_(options.config.serve),
        field_(options.config.field()),
        scene_(config_.roster_memory_s),
        encoder_(config_.detection, field_),
        robot_control_(config_, field_),
        simulator_command_(config_, field_),
        vision_to_(udpAddress(config_.vision_address, config_.vision_port)),
        tasks_to_(udpAddress(config_.tasks.address, config_.tasks.port)),
        sender_(UdpSocket::multicastSender(config_.multicast_ttl, config_.multicast_interface)),
        blue_(UdpSocket::bound(config_.control_address, config_.blue_port)),
        yellow_(UdpSocket::bound(config_.control_address, config_.yellow_port)),
        simulator_(UdpSocket::bound(config_.control_address, config_.simulator_port)),
        geometry_bytes_(geometryPacket(field_).SerializeAsString()) {
    bus().subscribe<nbmsg::vision_frame_t>(
        node::kChannelVision,
        [this](const nbmsg::vision_frame_t& msg, const std::string&) { onVision(msg); });
    bus().subscribe<nbmsg::nav_task_t>(
        node::kChannelNavTask,
        [this](const nbmsg::nav_task_t& msg, const std::string&) { onTask(msg); });
    bus().subscribe<nbmsg::task_event_t>(
        node::kChannelTaskEvent,
        [this](const nbmsg::task_event_t& msg, const std::string&) { onTaskEvent(msg); });
    for (const int fd : bus().fileDescriptors()) {
      watch(fd, [this] {
        woke_ = Clock::now();
        bus().handleFor(0);
      });
    }
    watch(blue_.fd(), [this] { drainControl(Team::kBlue, blue_); });
    watch(yellow_.fd(), [this] { drainControl(Team::kYellow, yellow_); });
    watch(simulator_.fd(), [this] { drainSimulator(); });
  }

 private:
  void tick(Clock::time_point now) override {
    if (now - last_geometry_ >= std::chrono::duration<double>(config_.geometry_period_s)) {
      last_geometry_ = now;
      send(geometry_bytes_, "geometry_packets_out");
    }
    // Nothing to say before the coach's first order: a run without a scenario sends none.
    if (tasks_seen_ && (tasks_changed_ || now - last_tasks_ >= std::chrono::duration<double>(
                                                                   config_.tasks.period_s))) {
      last_tasks_ = now;
      tasks_changed_ = false;
      const std::string bytes =
          board_.packet(latest_utime_, encoder_.clockOffsetSeconds()).SerializeAsString();
      if (sender_.sendTo(tasks_to_, bytes)) {
        count("task_lists_out");
      } else {
        reject({{"tasks:send_failed", "cannot send to " + tasks_to_.str()}});
      }
    }
  }

  void send(const std::string& bytes, const std::string& counter) {
    if (sender_.sendTo(vision_to_, bytes)) {
      count(counter);
    } else {
      reject({{"vision:send_failed", "cannot send to " + vision_to_.str()}});
    }
  }

  void onTask(const nbmsg::nav_task_t& msg) {
    std::vector<Problem> problems;
    const auto order = lcm_convert::taskOrder(msg, problems);
    reject(problems);
    if (!order) return;
    tasks_seen_ = true;
    if (board_.order(*order)) tasks_changed_ = true;
  }

  void onTaskEvent(const nbmsg::task_event_t& msg) {
    switch (msg.event) {
      case nbmsg::task_event_t::EVENT_FINISH:
      case nbmsg::task_event_t::EVENT_TIMEOUT:
      case nbmsg::task_event_t::EVENT_HALT_CUT:
      case nbmsg::task_event_t::EVENT_CANCEL:
        if (board_.ended(msg.task_id)) tasks_changed_ = true;
        break;
      case nbmsg::task_event_t::EVENT_SCENARIO_DONE:
        board_.done();
        tasks_seen_ = true;
        tasks_changed_ = true;
        break;
      default:
        break;  // START and TARGET_CHANGE come with their NAV_TASK
    }
  }

  void onVision(const nbmsg::vision_frame_t& msg) {
    if (auto problem = node::checkVision(msg)) {
      reject({{"vision_in:" + problem->kind, problem->detail}});
      return;
    }
    const VisionFrame frame = lcm_convert::visionFrame(msg);
    scene_.update(frame);
    started(msg.utime);
    latest_utime_ = msg.utime;
    latest_frame_ = msg.frame_number;
    send(encoder_.detectionPacket(frame, unixNowSeconds()).SerializeAsString(),
         "detection_packets_out");
    timings("vision").add(Clock::now() - woke_);
  }

  void drainControl(Team team, const UdpSocket& socket) {
    while (auto datagram = socket.receive()) {
      const auto received = Clock::now();
      const ControlResult result =
          robot_control_.translate(team, datagram->bytes.data(), datagram->bytes.size(), scene_);
      reject(result.problems);
      count(std::string("robot_controls_in_") + teamName(team));
      if (!result.commands.commands.empty()) {
        bus().publish(
            team == Team::kBlue ? node::kChannelCommandsBlue : node::kChannelCommandsYellow,
            lcm_convert::commandsMessage(result.commands, latest_utime_, latest_frame_));
        timings("robot_control").add(Clock::now() - received);
      }
      socket.sendTo(datagram->from, result.response.SerializeAsString());
    }
  }

  void drainSimulator() {
    while (auto datagram = simulator_.receive()) {
      const SimCommandResult result =
          simulator_command_.translate(datagram->bytes.data(), datagram->bytes.size(), scene_);
      reject(result.problems);
      count("simulator_commands_in");
      if (!result.empty()) {
        bus().publish(node::kChannelSimControl,
                      lcm_convert::simControlMessage(result.control, latest_utime_, ++seq_));
      }
      simulator_.sendTo(datagram->from, result.response.SerializeAsString());
    }
  }

  ServeConfig config_;
  FieldGeometry field_;
  Scene scene_;
  DetectionEncoder encoder_;
  RobotControlTranslator robot_control_;
  SimulatorCommandTranslator simulator_command_;
  UdpAddress vision_to_;
  UdpAddress tasks_to_;
  UdpSocket sender_;
  UdpSocket blue_;
  UdpSocket yellow_;
  UdpSocket simulator_;
  std::string geometry_bytes_;
  TaskBoard board_;
  bool tasks_seen_ = false;
  bool tasks_changed_ = false;
  Clock::time_point last_tasks_ = Clock::now() - std::chrono::hours(1);
  Clock::time_point last_geometry_ = Clock::now() - std::chrono::hours(1);
  Clock::time_point woke_ = Clock::now();
  std::int64_t latest_utime_ = 0;
  std::int64_t latest_frame_ = 0;
  std::int64_t seq_ = 0;
};

}  // namespace

int runServe(const Options& options) {
  ServeMode mode(options);
  return mode.run();
}

}  // namespace navbench::ssl::gateway
