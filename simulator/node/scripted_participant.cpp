// navbench-scripted: a small scripted lockstep participant. It places its team's robots,
// drives them with a fixed pattern from vision, and syncs every frame. Used by the demo,
// the lockstep benchmark (pattern idle), the delay calibration (pattern square-wave), the
// lockstep tests (--stall-at-frame) and the referee's golden runs (pattern constant:
// each robot placed at --positions and driven at its own constant --velocities, or
// parked with velocity 0:0).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "navbench/common/types.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "nbmsg/team_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace nb = navbench;
namespace node = navbench::node;

namespace {

constexpr const char* kProgram = "navbench-scripted";

enum class Pattern { kIdle, kSquare, kSquareWave, kConstant };

Pattern parsePattern(const std::string& name) {
  if (name == "idle") return Pattern::kIdle;
  if (name == "square") return Pattern::kSquare;
  if (name == "square-wave") return Pattern::kSquareWave;
  if (name == "constant") return Pattern::kConstant;
  throw std::invalid_argument("unknown pattern '" + name +
                              "' (expected idle, square, square-wave or constant)");
}

// "X:Y" -> (X, Y); throws naming the option and the bad item.
nb::Vec2 parsePair(const std::string& item, const std::string& option) {
  const auto colon = item.find(':');
  std::size_t used_x = 0;
  std::size_t used_y = 0;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    const std::string xs = item.substr(0, colon);
    const std::string ys = item.substr(colon + 1);
    const double x = std::stod(xs, &used_x);
    const double y = std::stod(ys, &used_y);
    if (used_x != xs.size() || used_y != ys.size() || !std::isfinite(x) || !std::isfinite(y)) {
      throw std::invalid_argument("trailing text");
    }
    return nb::Vec2(x, y);
  } catch (const std::exception&) {
    throw std::invalid_argument("--" + option + " needs X:Y items, got '" + item + "'");
  }
}

std::vector<nb::Vec2> parsePairs(const std::vector<std::string>& items, const std::string& option) {
  std::vector<nb::Vec2> out;
  out.reserve(items.size());
  for (const auto& item : items) out.push_back(parsePair(item, option));
  return out;
}

struct Settings {
  Pattern pattern = Pattern::kSquare;
  nb::Team team = nb::Team::kBlue;
  int robots = 1;
  // extra robots of the other team, placed and left standing (benchmark load)
  int other_team_robots = 0;
  double speed_mps = 1.5;
  // square-wave: seconds at full speed, then the same at zero, per repetition
  double half_period_s = 0.25;
  int repetitions = 30;
  double start_s = 0.5;
  // constant: one placement per robot (empty: the home positions) and one velocity per
  // robot (a single one applies to all), field frame, m and m/s
  std::vector<nb::Vec2> positions_m;
  std::vector<nb::Vec2> velocities_mps;
  long long stall_at_frame = -1;
  long long inject_bad_input_at_frame = -1;
};

class Scripted {
 public:
  Scripted(node::Bus& bus, const Settings& settings) : bus_(bus), s_(settings) {
    bus_.subscribe<nbmsg::vision_frame_t>(
        node::kChannelVision,
        [this](const nbmsg::vision_frame_t& frame, const std::string&) { onVision(frame); });
  }

  // Runs at the end of every frame, before SYNC.
  void onFrameEnd(const nbmsg::sim_truth_t& truth) {
    if (!placed_ && s_.robots + s_.other_team_robots > 0) {
      place();
      placed_ = true;
    }
    if (s_.stall_at_frame >= 0 && truth.frame_number >= s_.stall_at_frame) {
      std::cerr << kProgram << ": stalling at frame " << truth.frame_number << " (--stall-at-frame)"
                << std::endl;
      while (!node::stopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (truth.frame_number == s_.inject_bad_input_at_frame) injectBadInput(truth);
    if (finished_ && !stop_sent_) {
      nbmsg::sim_control_t control{};
      control.utime = truth.utime;
      control.stop = true;
      control.num_placements = 0;
      bus_.publish(node::kChannelSimControl, control);
      stop_sent_ = true;
    }
  }

 private:
  // One of each kind of bad input the simulator must reject and survive (the lockstep
  // tests check its counters). Sent before SYNC, so it lands in this frame.
  void injectBadInput(const nbmsg::sim_truth_t& truth) {
    const std::vector<std::uint8_t> garbage = {0xde, 0xad, 0xbe, 0xef, 0x01, 0x02, 0x03};
    bus_.publishBytes(node::kChannelCommandsBlue, garbage.data(),
                      static_cast<unsigned>(garbage.size()));
    nbmsg::sim_control_t control{};
    control.num_placements = 0;
    std::vector<std::uint8_t> encoded(static_cast<std::size_t>(control.getEncodedSize()));
    control.encode(encoded.data(), 0, static_cast<int>(encoded.size()));
    bus_.publishBytes(node::kChannelSimControl, encoded.data(),
                      static_cast<unsigned>(encoded.size() / 2));  // truncated
    auto command_with = [&](int16_t id, double vx) {
      nbmsg::team_commands_t out{};
      out.utime = truth.utime;
      out.team = nbmsg::team_t::BLUE;
      nbmsg::robot_command_t command{};
      command.id = id;
      command.vx = vx;
      out.commands.push_back(command);
      out.num_commands = 1;
      return out;
    };
    bus_.publish(node::kChannelCommandsBlue, command_with(0, std::nan("")));  // not finite
    bus_.publish(node::kChannelCommandsBlue, command_with(42, 1.0));          // unknown id
    bus_.publish(node::kChannelCommandsBlue, command_with(10, 1.0));          // not on field
    bus_.publish(node::kChannelCommandsYellow, command_with(0, 1.0));         // wrong team
  }

  nb::Vec2 home(int id) const {
    if (s_.pattern == Pattern::kConstant && id < static_cast<int>(s_.positions_m.size())) {
      return s_.positions_m[static_cast<std::size_t>(id)];
    }
    const double side = s_.team == nb::Team::kBlue ? -1.0 : 1.0;
    if (s_.pattern == Pattern::kSquareWave) return nb::Vec2(side * 3.0, 0.5 * id);
    // three robots per row: integer division on purpose
    return nb::Vec2(side * (1.0 + 0.5 * (id % 3)),
                    -1.0 + 0.5 * (id / 3));  // NOLINT(bugprone-integer-division)
  }

  void place() {
    nbmsg::sim_control_t control{};
    const int8_t own = s_.team == nb::Team::kBlue ? nbmsg::team_t::BLUE : nbmsg::team_t::YELLOW;
    for (int id = 0; id < s_.robots + s_.other_team_robots; ++id) {
      const bool other = id >= s_.robots;
      const int robot_id = other ? id - s_.robots : id;
      nbmsg::robot_placement_t placement{};
      placement.team = other ? static_cast<int8_t>(1 - own) : own;
      placement.id = static_cast<int16_t>(robot_id);
      placement.present = true;
      // the other team stands mirrored on the far half
      placement.x = other ? -home(robot_id).x() : home(robot_id).x();
      placement.y = home(robot_id).y();
      placement.theta = 0.0;
      control.placements.push_back(placement);
    }
    control.num_placements = static_cast<int16_t>(control.placements.size());
    control.seq = 1;
    bus_.publish(node::kChannelSimControl, control);
  }

  void onVision(const nbmsg::vision_frame_t& frame) {
    if (s_.pattern == Pattern::kIdle) return;
    const double t = nb::utimeToSeconds(frame.utime);
    nbmsg::team_commands_t out{};
    out.utime = frame.utime;
    out.team = s_.team == nb::Team::kBlue ? nbmsg::team_t::BLUE : nbmsg::team_t::YELLOW;
    out.vision_frame = frame.frame_number;
    for (const auto& robot : frame.robots) {
      if (robot.team != out.team || robot.id >= s_.robots) continue;
      nbmsg::robot_command_t command{};
      command.id = robot.id;
      command.frame = nbmsg::robot_command_t::FRAME_FIELD;
      const nb::Vec2 v = velocityFor(robot, t);
      command.vx = v.x();
      command.vy = v.y();
      out.commands.push_back(command);
    }
    out.num_commands = static_cast<int16_t>(out.commands.size());
    bus_.publish(
        s_.team == nb::Team::kBlue ? node::kChannelCommandsBlue : node::kChannelCommandsYellow,
        out);
  }

  nb::Vec2 velocityFor(const nbmsg::robot_detection_t& robot, double t) {
    if (s_.pattern == Pattern::kConstant) {
      if (t < s_.start_s || s_.velocities_mps.empty()) return nb::Vec2::Zero();
      const std::size_t i =
          std::min(static_cast<std::size_t>(robot.id), s_.velocities_mps.size() - 1);
      return s_.velocities_mps[i];
    }
    if (s_.pattern == Pattern::kSquareWave) {
      // Full speed for half a period, zero for the other half; the half period is short
      // of the time to reach full speed, so the speed has one clear peak per repetition.
      if (t < s_.start_s) return nb::Vec2::Zero();
      const int half = static_cast<int>(std::floor((t - s_.start_s) / s_.half_period_s));
      if (half >= 2 * s_.repetitions) {
        finished_ = true;
        return nb::Vec2::Zero();
      }
      return half % 2 == 0 ? nb::Vec2(s_.speed_mps, 0.0) : nb::Vec2::Zero();
    }
    // Square: visit the corners of a 1 m square around home, proportional approach.
    int& corner = corner_[robot.id];
    const nb::Vec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const nb::Vec2 target = home(robot.id) + 0.8 * corners[corner];
    const nb::Vec2 error = target - nb::Vec2(robot.x, robot.y);
    if (error.norm() < 0.05) corner = (corner + 1) % 4;
    nb::Vec2 v = 3.0 * error;
    if (v.norm() > s_.speed_mps) v *= s_.speed_mps / v.norm();
    return v;
  }

  node::Bus& bus_;
  Settings s_;
  bool placed_ = false;
  bool finished_ = false;
  bool stop_sent_ = false;
  std::map<int, int> corner_;
};

void declareOptions(node::Args& args) {
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("name", "scripted", "participant name used in READY and SYNC");
  args.option("team", "blue", "team whose robots it places and commands");
  args.option("pattern", "square", "idle (sync only), square, square-wave or constant");
  args.option("robots", "1", "number of robots to place and drive");
  args.option("other-team-robots", "0", "robots of the other team to place and leave standing");
  args.option("speed", "1.5", "commanded speed, m/s");
  args.option("half-period-s", "0.25", "square-wave: time at full speed, s");
  args.option("repetitions", "30", "square-wave: number of repetitions, then stop the run");
  args.option("start-s", "0.5", "square-wave and constant: sim time the driving starts, s");
  args.option("positions", "",
              "constant: X:Y per robot, comma-separated, m (default: the home positions)");
  args.option("velocities", "",
              "constant: VX:VY per robot (or one for all), comma-separated, m/s; 0:0 parks");
  args.option("stall-at-frame", "-1", "stop syncing at this frame (tests the deadline)");
  args.option("inject-bad-input-at-frame", "-1",
              "publish one of each kind of bad input at this frame (tests rejection)");
}

int robotCount(const node::Args& args, const std::string& option) {
  const long long count = args.integer(option);
  if (count < 0 || count > 11) {
    throw std::invalid_argument("--" + option + " must be 0..11, got " + args.str(option));
  }
  return static_cast<int>(count);
}

// Throws std::invalid_argument naming the bad option.
Settings settingsFrom(const node::Args& args) {
  Settings settings;
  settings.pattern = parsePattern(args.str("pattern"));
  settings.team = nb::parseTeam(args.str("team"));
  settings.robots = robotCount(args, "robots");
  settings.other_team_robots = robotCount(args, "other-team-robots");
  settings.speed_mps = args.num("speed");
  settings.half_period_s = args.num("half-period-s");
  settings.repetitions = static_cast<int>(args.integer("repetitions"));
  settings.start_s = args.num("start-s");
  settings.positions_m = parsePairs(args.list("positions"), "positions");
  settings.velocities_mps = parsePairs(args.list("velocities"), "velocities");
  if (!settings.positions_m.empty() &&
      static_cast<int>(settings.positions_m.size()) != settings.robots) {
    throw std::invalid_argument("--positions lists " + std::to_string(settings.positions_m.size()) +
                                " robots but --robots is " + std::to_string(settings.robots));
  }
  settings.stall_at_frame = args.integer("stall-at-frame");
  settings.inject_bad_input_at_frame = args.integer("inject-bad-input-at-frame");
  if (settings.half_period_s <= 0.0) throw std::invalid_argument("--half-period-s must be > 0");
  return settings;
}

}  // namespace

int main(int argc, char** argv) {
  node::Args args(kProgram, "A scripted lockstep participant for demos, benchmarks and tests.");
  declareOptions(args);
  try {
    if (!args.parse(argc, argv)) return 0;
    const Settings settings = settingsFrom(args);
    node::installStopSignals();
    node::Bus bus(kProgram, args.str("lcm-url"));
    Scripted scripted(bus, settings);
    node::LockstepParticipant participant(
        bus, args.str("name"), "0.1.0", "",
        [&scripted](const nbmsg::sim_truth_t& truth) { scripted.onFrameEnd(truth); });
    return participant.run();
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
