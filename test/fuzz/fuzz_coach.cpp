// navbench-fuzz-coach: navbench-coach's input path: Bus's decode guards on its four
// channels, the LockstepParticipant's SIM_TRUTH (checkTruth) and PROCESS_STATUS handling,
// and the NAV_TELEMETRY batch check the coach applies before its task bookkeeping
// (checkTelemetry). The Coach library itself is not built here.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/validate.hpp"
#include "nbmsg/nav_telemetry_batch_t.hpp"
#include "nbmsg/referee_state_t.hpp"

namespace node = navbench::node;

namespace {

struct CoachInputs {
  node::Bus bus{"navbench-fuzz-coach", "memq://"};
  node::LockstepParticipant participant{bus, "coach", "fuzz", "", [](const nbmsg::sim_truth_t&) {}};
  std::size_t touched = 0;

  CoachInputs() {
    bus.subscribe<nbmsg::nav_telemetry_batch_t>(
        node::kChannelNavTelemetry,
        [this](const nbmsg::nav_telemetry_batch_t& msg, const std::string&) {
          if (auto problem = node::checkTelemetry(msg)) {
            bus.report().reject(problem->kind, problem->detail);
            return;
          }
          for (const auto& robot : msg.robots) {
            touched += robot.samples.size() + robot.obstacles.size() + robot.strategy.size();
          }
        });
    bus.subscribe<nbmsg::referee_state_t>(
        node::kChannelReferee, [this](const nbmsg::referee_state_t& state, const std::string&) {
          touched += static_cast<std::size_t>(state.game_state & 3);
        });
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // One bus for the whole run, as in a node: each kind of rejection prints once.
  static CoachInputs inputs;
  navbench::fuzz::feed(inputs.bus, navbench::fuzz::coachChannels(), data, size);
  return 0;
}
