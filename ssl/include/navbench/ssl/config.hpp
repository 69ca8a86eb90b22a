#pragma once
// Every setting of the SSL gateway and the log converter, declared once with the
// parameter mechanism (docs/parameters.md, docs/ssl_protocols.md). Addresses and ports
// default to the league's; units are in the names.

#include <stdexcept>
#include <string>

#include "navbench/common/field.hpp"
#include "navbench/common/params.hpp"

namespace navbench::ssl {

/// A robot's four omni wheels, for turning MoveWheelVelocity into a body velocity. The
/// defaults are navbench-sim's (sim/config.hpp OmniWheelConfig; a test keeps them equal).
/// Angles are measured counter-clockwise from the robot's front (its x axis).
struct WheelConfig {
  double front_left_deg = 60.0;
  double back_left_deg = 135.0;
  double back_right_deg = 225.0;
  double front_right_deg = 300.0;
  double distance_m = 0.078;  // body centre to wheel contact point
  // true: a positive wheel speed drives the robot counter-clockwise about its centre
  // (navbench-sim's convention); false: clockwise
  bool positive_counterclockwise = true;
  template <class V>
  void declare(V& v) {
    v.number("front_left_deg", front_left_deg, "deg", params::between(0, 90),
             "front-left wheel position, counter-clockwise from the robot's front");
    v.number("back_left_deg", back_left_deg, "deg", params::between(90, 180),
             "back-left wheel position");
    v.number("back_right_deg", back_right_deg, "deg", params::between(180, 270),
             "back-right wheel position");
    v.number("front_right_deg", front_right_deg, "deg", params::between(270, 360),
             "front-right wheel position");
    v.number("distance_m", distance_m, "m", params::above(0.0),
             "body centre to wheel contact point");
    v.flag("positive_counterclockwise", positive_counterclockwise,
           "a positive MoveWheelVelocity speed turns the robot counter-clockwise");
  }
};

/// What a command may ask before it is rejected as a corrupt number (the simulator clamps
/// plausible ones to the robot's own limits).
struct CommandLimits {
  double max_speed_mps = 10.0;
  double max_angular_radps = 50.0;
  double max_kick_speed_mps = 10.0;
  double max_dribbler_rpm = 100000.0;
  double max_ball_speed_mps = 15.0;
  template <class V>
  void declare(V& v) {
    v.number("max_speed_mps", max_speed_mps, "m/s", params::above(0.0),
             "reject a robot velocity or wheel rim speed above this");
    v.number("max_angular_radps", max_angular_radps, "rad/s", params::above(0.0),
             "reject an angular velocity above this");
    v.number("max_kick_speed_mps", max_kick_speed_mps, "m/s", params::above(0.0),
             "reject a kick speed above this (the simulator caps kicks at its own limit)");
    v.number("max_dribbler_rpm", max_dribbler_rpm, "rpm", params::above(0.0),
             "reject a dribbler speed above this");
    v.number("max_ball_speed_mps", max_ball_speed_mps, "m/s", params::above(0.0),
             "reject a ball teleport faster than this");
  }
};

/// When a robot's dribbler touches the ball (RobotFeedback.dribbler_ball_contact): the
/// simulator's kick condition (sim/config.hpp kick_touch_margin_m, kick_max_bearing_rad).
struct DribblerContactConfig {
  double reach_margin_m = 0.01;
  double max_bearing_rad = 0.5235987755982988;
  template <class V>
  void declare(V& v) {
    v.number("reach_margin_m", reach_margin_m, "m", params::atLeast(0.0),
             "gap beyond touching at which the ball still counts as at the dribbler");
    v.number("max_bearing_rad", max_bearing_rad, "rad", params::between(0.0, 3.15),
             "largest bearing of the ball from the robot's front");
  }
};

enum class VisionClock { kSim, kUnix };

/// How navbench's vision frames become SSL detections.
struct DetectionEncoding {
  int camera_id = 0;
  // sim: t_capture / t_sent are sim seconds; unix: sim seconds plus the wall-clock offset
  // of the first frame (what league tools that compare with their own clock expect)
  VisionClock clock = VisionClock::kSim;
  // the virtual overhead camera that gives pixel_x / pixel_y: pixels per metre, image
  // centre at the field centre, image y pointing to the field's -y
  double pixels_per_m = 100.0;
  template <class V>
  void declare(V& v) {
    v.integer("camera_id", camera_id, "", params::between(0, 255),
              "camera_id of every detection (one camera sees the whole field)");
    v.choice("clock", clock,
             params::Choices<VisionClock>{{"sim", VisionClock::kSim}, {"unix", VisionClock::kUnix}},
             "clock of t_capture/t_sent: sim seconds, or sim seconds moved to UNIX time");
    v.number("pixels_per_m", pixels_per_m, "px/m", params::above(0.0),
             "scale of the virtual camera that fills pixel_x/pixel_y");
  }
};

enum class LocalFrame { kRobot, kField };

/// --serve with a scenario: where the coach's running tasks go for a team AI
/// (navbench_tasks.proto). Not a league port: the league has no such message.
struct TaskChannel {
  std::string address = "224.5.23.2";
  int port = 10050;
  double period_s = 0.1;
  template <class V>
  void declare(V& v) {
    v.text("address", address, "multicast group (or host) the task list goes to");
    v.integer("port", port, "", params::between(1, 65535), "its port");
    v.number("period_s", period_s, "s", params::above(0.0),
             "wall time between task lists when nothing changes (a change is sent at once)");
  }
};

/// --serve: navbench-sim speaks as an SSL simulator.
struct ServeConfig {
  std::string vision_address = "224.5.23.2";
  int vision_port = 10020;
  std::string multicast_interface;  // empty: the kernel's route for the group
  int multicast_ttl = 1;
  std::string control_address = "0.0.0.0";
  int blue_port = 10301;
  int yellow_port = 10302;
  int simulator_port = 10300;
  double geometry_period_s = 1.0;
  double roster_memory_s = 1.0;
  LocalFrame local_velocity_frame = LocalFrame::kRobot;
  DetectionEncoding detection;
  CommandLimits limits;
  WheelConfig wheels;
  DribblerContactConfig dribbler;
  TaskChannel tasks;
  template <class V>
  void declare(V& v) {
    v.text("vision_address", vision_address, "multicast group the detections go to");
    v.integer("vision_port", vision_port, "", params::between(1, 65535),
              "vision port: 10020 is grSim's, 10006 ssl-vision's and the league tools'");
    v.text("multicast_interface", multicast_interface,
           "IPv4 address of the interface to send multicast on (empty: the route's)");
    v.integer("multicast_ttl", multicast_ttl, "", params::between(0, 255),
              "multicast TTL (0 keeps packets on this host)");
    v.text("control_address", control_address, "address the control ports listen on");
    v.integer("blue_port", blue_port, "", params::between(1, 65535), "RobotControl, blue");
    v.integer("yellow_port", yellow_port, "", params::between(1, 65535), "RobotControl, yellow");
    v.integer("simulator_port", simulator_port, "", params::between(1, 65535), "SimulatorCommand");
    v.number("geometry_period_s", geometry_period_s, "s", params::above(0.0),
             "wall time between geometry packets");
    v.number("roster_memory_s", roster_memory_s, "s", params::above(0.0),
             "a robot seen in vision within this much sim time is on the field");
    v.choice(
        "local_velocity_frame", local_velocity_frame,
        params::Choices<LocalFrame>{{"robot", LocalFrame::kRobot}, {"field", LocalFrame::kField}},
        "robot: local and wheel velocities go to the simulator in the robot frame, "
        "turned by its true heading; field: turned here by the last seen heading");
    v.section("detection", detection, "how vision frames become SSL detections");
    v.section("limits", limits, "values rejected as corrupt");
    v.section("wheels", wheels, "wheel geometry for MoveWheelVelocity");
    v.section("dribbler", dribbler, "when RobotFeedback reports dribbler contact");
    v.section("tasks", tasks, "the coach's navigation tasks for a team AI (NavbenchTaskList)");
  }
};

enum class TimeOrigin { kFirstPacket, kAbsolute };

/// How received (or logged) SSL packets get navbench sim time (docs/ssl_protocols.md).
struct TimeBaseConfig {
  TimeOrigin origin = TimeOrigin::kFirstPacket;
  double first_utime_s = 1.0;
  double max_latency_s = 1.0;
  template <class V>
  void declare(V& v) {
    v.choice("origin", origin,
             params::Choices<TimeOrigin>{{"first_packet", TimeOrigin::kFirstPacket},
                                         {"absolute", TimeOrigin::kAbsolute}},
             "first_packet: the first packet's receive time is first_utime_s; absolute: the "
             "receive time is the sim time (logs written by navbench)");
    v.number("first_utime_s", first_utime_s, "s", params::atLeast(0.0),
             "sim time of the first packet (leaves room for its capture time before it)");
    v.number("max_latency_s", max_latency_s, "s", params::above(0.0),
             "reject a detection whose t_sent - t_capture is negative or above this");
  }
};

/// Detections of several cameras become one navbench frame.
struct CameraMergeConfig {
  double camera_timeout_s = 0.5;
  double max_wait_s = 0.03;
  double ball_merge_distance_m = 0.1;
  template <class V>
  void declare(V& v) {
    v.number("camera_timeout_s", camera_timeout_s, "s", params::above(0.0),
             "a camera not heard from for this long no longer completes a frame");
    v.number("max_wait_s", max_wait_s, "s", params::above(0.0),
             "publish an incomplete frame after waiting this long for the other cameras");
    v.number("ball_merge_distance_m", ball_merge_distance_m, "m", params::atLeast(0.0),
             "balls of two cameras closer than this are one ball");
  }
};

/// --client: navbench's planners on an external SSL simulator or field.
struct ClientConfig {
  std::string vision_address = "224.5.23.2";
  int vision_port = 10020;
  std::string referee_address = "224.5.23.1";
  int referee_port = 10003;
  std::string multicast_interface;  // empty: any
  std::string simulator_host = "127.0.0.1";
  int blue_port = 10301;
  int yellow_port = 10302;
  int simulator_port = 10300;
  double dribbler_speed_rpm = 1000.0;
  double vision_timeout_s = 0.0;
  TimeBaseConfig time;
  CameraMergeConfig merge;
  template <class V>
  void declare(V& v) {
    v.text("vision_address", vision_address, "multicast group of the SSL vision");
    v.integer("vision_port", vision_port, "", params::between(1, 65535),
              "vision port: 10020 is grSim's, 10006 ssl-vision's");
    v.text("referee_address", referee_address, "multicast group of the game controller");
    v.integer("referee_port", referee_port, "", params::between(1, 65535), "game controller port");
    v.text("multicast_interface", multicast_interface,
           "IPv4 address of the interface to join the groups on (empty: any)");
    v.text("simulator_host", simulator_host, "IPv4 address of the external simulator");
    v.integer("blue_port", blue_port, "", params::between(1, 65535), "its RobotControl port, blue");
    v.integer("yellow_port", yellow_port, "", params::between(1, 65535),
              "its RobotControl port, yellow");
    v.integer("simulator_port", simulator_port, "", params::between(1, 65535),
              "its SimulatorCommand port");
    v.number("dribbler_speed_rpm", dribbler_speed_rpm, "rpm", params::above(0.0),
             "dribbler_speed sent for a command with the dribbler on");
    v.number("vision_timeout_s", vision_timeout_s, "s", params::atLeast(0.0),
             "fail (exit 3) when no SSL vision has arrived this long after the start; 0: wait");
    v.section("time", time, "time base of the VISION frames");
    v.section("merge", merge, "merging the cameras");
  }
};

struct GatewayConfig {
  std::string division = "B";
  ServeConfig serve;
  ClientConfig client;
  template <class V>
  void declare(V& v) {
    v.text("division", division, "field of the run: A or B (geometry, teleport bounds)");
    v.section("serve", serve, "--serve: navbench-sim as an SSL simulator");
    v.section("client", client, "--client: navbench on an external SSL simulator");
  }
  void validate() const { FieldGeometry::byDivision(division); }
  FieldGeometry field() const { return FieldGeometry::byDivision(division); }
};

/// navbench-ssl-log.
struct LogConvertConfig {
  std::string division = "B";
  double geometry_period_s = 1.0;
  double referee_period_s = 0.1;
  double epoch_s = 0.0;
  std::string blue_name = "navbench blue";
  std::string yellow_name = "navbench yellow";
  DetectionEncoding detection;
  TimeBaseConfig time;
  CameraMergeConfig merge;
  template <class V>
  void declare(V& v) {
    v.text("division", division, "field of the run (--to ssl geometry): A or B");
    v.number("geometry_period_s", geometry_period_s, "s", params::above(0.0),
             "--to ssl: sim time between geometry packets");
    v.number("referee_period_s", referee_period_s, "s", params::above(0.0),
             "--to ssl: sim time between Referee packets when nothing changes");
    v.number("epoch_s", epoch_s, "s", params::atLeast(0.0),
             "--to ssl: added to sim time for the receive times and Referee timestamps");
    v.text("blue_name", blue_name, "--to ssl: TeamInfo.name of blue");
    v.text("yellow_name", yellow_name, "--to ssl: TeamInfo.name of yellow");
    v.section("detection", detection, "--to ssl: how vision frames become detections");
    v.section("time", time, "--to lcm: time base of the VISION frames");
    v.section("merge", merge, "--to lcm: merging the cameras");
  }
  void validate() const { FieldGeometry::byDivision(division); }
  FieldGeometry field() const { return FieldGeometry::byDivision(division); }
};

}  // namespace navbench::ssl
