// navbench-fuzz-referee: navbench-referee's live input path, wired as referee_node.cpp's
// runLive wires it: the LockstepParticipant's SIM_TRUTH (checkTruth, then Judge::onTruth
// and the REFEREE state it publishes), and subscribeLiveInputs (live_inputs.cpp):
// REFEREE_COMMAND into Judge::onCommand and, in vision mode, VISION through checkVision
// into Judge::onVision. Judge and the wiring are the node's own code, compiled in.
// Byte 0: channel = byte % 4, mode = (byte / 4) % 2 (0 truth, 1 vision).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_bus.hpp"
#include "judge.hpp"
#include "live_inputs.hpp"
#include "navbench/node/lockstep.hpp"

namespace node = navbench::node;
namespace rn = navbench::referee_node;

namespace {

struct RefereeInputs {
  explicit RefereeInputs(rn::Input input)
      : judge(input, navbench::referee::RefereeSettings{}, bus.report()) {
    rn::subscribeLiveInputs(
        bus, judge, [this](const std::vector<rn::JudgedEvent>& events) { publish(events); });
  }

  void publish(const std::vector<rn::JudgedEvent>& events) {
    for (const rn::JudgedEvent& judged : events)
      bus.publish(node::kChannelGameEvent, judged.message);
  }

  node::Bus bus{"navbench-fuzz-referee", "memq://"};
  rn::Judge judge;
  node::LockstepParticipant participant{
      bus, "referee", "fuzz", "", [this](const nbmsg::sim_truth_t& truth) {
        publish(judge.onTruth(truth));
        bus.publish(node::kChannelReferee, judge.state(truth.utime));
      }};
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& channels = navbench::fuzz::refereeChannels();
  // One referee per mode for the whole run, as in a node: the judge keeps its history
  // (vision filter, rule state) from message to message, and each kind of rejection
  // prints once.
  static RefereeInputs truth_mode(rn::Input::kTruth);
  static RefereeInputs vision_mode(rn::Input::kVision);
  const bool vision = (data[0] / channels.size()) % 2 == 1;
  navbench::fuzz::feed(vision ? vision_mode.bus : truth_mode.bus, channels, data, size);
  return 0;
}
