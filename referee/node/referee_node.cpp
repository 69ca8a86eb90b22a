// navbench-referee: the automatic referee. Live, it is a lockstep participant that judges
// every frame (SIM_TRUTH, or VISION through its own filter) and publishes GAME_EVENT per
// foul and REFEREE per frame before its SYNC. With --replay it judges a recorded log with
// the same code. Library: referee/ (docs/referee.md). Channels: docs/lcm_channels.md.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "judge.hpp"
#include "live_inputs.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/referee/config_file.hpp"
#include "replay.hpp"

namespace nb = navbench;
namespace node = navbench::node;
namespace rn = navbench::referee_node;

namespace {

constexpr const char* kProgram = "navbench-referee";
constexpr const char* kVersion = "0.1.0";
// every this many frames a HEARTBEAT with the counters, as the simulator does
constexpr std::int64_t kHeartbeatFrames = 600;

// FNV-1a of the config file's text: the PROCESS_STATUS config hash (empty without one).
std::string configHash(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  std::uint64_t hash = 1469598103934665603ULL;
  for (const unsigned char c : text.str()) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

int runLive(const node::Args& args, rn::Input input, const nb::referee::RefereeSettings& settings) {
  node::installStopSignals();
  node::Bus bus(kProgram, args.str("lcm-url"));
  rn::Judge judge(input, settings, bus.report());
  std::map<std::string, std::int64_t> by_type;
  auto publish = [&](const std::vector<rn::JudgedEvent>& events) {
    for (const rn::JudgedEvent& judged : events) {
      bus.publish(node::kChannelGameEvent, judged.message);
      ++by_type[nb::referee::gameEventTypeName(judged.event.type)];
    }
  };
  rn::subscribeLiveInputs(bus, judge, publish);
  const std::string name = args.str("participant-name");
  node::LockstepParticipant* self = nullptr;
  node::LockstepParticipant participant(
      bus, name, kVersion, configHash(args.str("config")),
      [&](const nbmsg::sim_truth_t& truth) {
        // SIM_TRUTH closes the frame: judge (truth mode), publish, then the participant
        // sends SYNC.
        publish(judge.onTruth(truth));
        bus.publish(node::kChannelReferee, judge.state(truth.utime));
        if (self != nullptr && (self->framesHandled() + 1) % kHeartbeatFrames == 0) {
          self->publishStatus(nbmsg::process_status_t::STATE_HEARTBEAT, "running");
        }
      });
  self = &participant;
  const int code = participant.run();
  std::cerr << kProgram << " (" << name << "): " << participant.framesHandled() << " frames, "
            << judge.framesJudged() << " judged from " << rn::inputName(input) << ", "
            << judge.eventsFound() << " events";
  for (const auto& [type, count] : by_type) std::cerr << ", " << type << " " << count;
  std::cerr << ", " << bus.report().total() << " rejected inputs\n" << bus.report().summary();
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  node::Args args(kProgram,
                  "The navbench automatic referee: bot crashes, defense-area invasions, STOP\n"
                  "and HALT rules (docs/referee.md). Live it is a lockstep participant that\n"
                  "publishes GAME_EVENT per foul and REFEREE per frame; with --replay it judges\n"
                  "a recorded LCM log offline with the same code.");
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("input", "truth", "judge from truth (SIM_TRUTH, exact) or vision (VISION, filtered)");
  args.option("division", "B", "field division, A or B");
  args.option("config", "", "YAML file: rules on/off, thresholds, keeper, vision filter");
  args.option("participant-name", "referee", "lockstep participant name in READY and SYNC");
  args.option("replay", "", "judge this LCM log offline instead of joining a bus");
  args.flag("json-lines", "--replay: one JSON object per event on stdout");
  args.option("out", "", "--replay: write a copy of the log with GAME_EVENT and REFEREE added");
  try {
    if (!args.parse(argc, argv)) return 0;
    const rn::Input input = rn::parseInput(args.str("input"));
    const nb::FieldGeometry field = nb::FieldGeometry::byDivision(args.str("division"));
    nb::referee::RefereeSettings settings;
    settings.referee.field = field;
    if (!args.str("config").empty()) {
      settings = nb::referee::loadRefereeSettings(args.str("config"), field);
    }
    const std::string replay = args.str("replay");
    if (replay.empty()) {
      if (args.on("json-lines") || !args.str("out").empty()) {
        throw std::invalid_argument("--json-lines and --out need --replay LOG");
      }
      return runLive(args, input, settings);
    }
    if (args.str("out") == replay) {
      throw std::invalid_argument("--out must differ from the --replay log");
    }
    node::BadInputReport report(kProgram);
    rn::Judge judge(input, settings, report);
    rn::ReplayOptions options;
    options.log_path = replay;
    options.json_lines = args.on("json-lines");
    options.out_path = args.str("out");
    return rn::runReplay(options, judge, report, std::cout, std::cerr);
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
