// navbench-referee: the automatic referee. Live, it is a lockstep participant that judges
// every frame (SIM_TRUTH, or VISION through its own filter) and publishes GAME_EVENT per
// foul and REFEREE per frame before its SYNC. With --replay it judges a recorded log with
// the same code. Library: referee/ (docs/referee.md). Channels: docs/lcm_channels.md.

#include <iostream>
#include <map>

#include "judge.hpp"
#include "live_inputs.hpp"
#include "navbench/common/params.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/param_options.hpp"
#include "navbench/referee/config_file.hpp"
#include "replay.hpp"
#include "settings_options.hpp"

namespace nb = navbench;
namespace node = navbench::node;
namespace rn = navbench::referee_node;

namespace {

constexpr const char* kProgram = "navbench-referee";
constexpr const char* kVersion = "0.1.0";
// every this many frames a HEARTBEAT with the counters, as the simulator does
constexpr std::int64_t kHeartbeatFrames = 600;

int runLive(const node::Args& args, rn::Input input, const nb::referee::RefereeSettings& settings) {
  const node::TickSource tick_source = node::tickSource(args);
  if (tick_source.kind == node::TickKind::kVision && input != rn::Input::kVision) {
    throw std::invalid_argument("--tick vision has no SIM_TRUTH to judge: add --input vision");
  }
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
      bus, name, kVersion, nb::params::configHash(settings), tick_source,
      [&](const node::FrameTick& tick) {
        // The tick closes the frame: judge (truth mode; vision frames were judged as they
        // came), publish the state, then the participant sends SYNC (truth tick only).
        if (tick.truth != nullptr) publish(judge.onTruth(*tick.truth));
        bus.publish(node::kChannelReferee, judge.state(tick.utime));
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

int replayLog(const node::Args& args, rn::Input input,
              const nb::referee::RefereeSettings& settings) {
  if (args.str("out") == args.str("replay")) {
    throw std::invalid_argument("--out must differ from the --replay log");
  }
  node::BadInputReport report(kProgram);
  rn::Judge judge(input, settings, report);
  rn::ReplayOptions options;
  options.log_path = args.str("replay");
  options.json_lines = args.on("json-lines");
  options.out_path = args.str("out");
  options.vision_tick = node::tickSource(args).kind == node::TickKind::kVision;
  if (options.vision_tick && input != rn::Input::kVision) {
    throw std::invalid_argument("--tick vision has no SIM_TRUTH to judge: add --input vision");
  }
  return rn::runReplay(options, judge, report, std::cout, std::cerr);
}

void declareOptions(node::Args& args) {
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("input", "truth", "judge from truth (SIM_TRUTH, exact) or vision (VISION, filtered)");
  args.option("division", "B", "field division, A or B");
  rn::declareSettingsOptions(args);
  args.option("participant-name", "referee", "lockstep participant name in READY and SYNC");
  args.option("replay", "", "judge this LCM log offline instead of joining a bus");
  args.flag("json-lines", "--replay: one JSON object per event on stdout");
  args.option("out", "", "--replay: write a copy of the log with GAME_EVENT and REFEREE added");
  node::declareTickOptions(args);
}

}  // namespace

int main(int argc, char** argv) {
  node::Args args(kProgram,
                  "The navbench automatic referee: bot crashes, defense-area invasions, STOP\n"
                  "and HALT rules (docs/referee.md). Live it is a lockstep participant that\n"
                  "publishes GAME_EVENT per foul and REFEREE per frame; with --replay it judges\n"
                  "a recorded LCM log offline with the same code.");
  declareOptions(args);
  try {
    if (!args.parse(argc, argv)) return 0;
    const rn::Input input = rn::parseInput(args.str("input"));
    const nb::referee::RefereeSettings settings = rn::settingsFromArgs(args);
    if (node::printDefaultsRequested(args)) {
      std::cout << nb::params::defaultsYaml(settings);
      return 0;
    }
    if (!args.str("replay").empty()) return replayLog(args, input, settings);
    if (args.on("json-lines") || !args.str("out").empty()) {
      throw std::invalid_argument("--json-lines and --out need --replay LOG");
    }
    return runLive(args, input, settings);
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
