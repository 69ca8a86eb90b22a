// navbench-fuzz-planner: navbench-planner's input path: Bus's decode guards on its five
// channels, the LockstepParticipant's SIM_TRUTH (checkTruth) and PROCESS_STATUS handling,
// and the whole-frame VISION check (checkVision) the node applies before its world model.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/validate.hpp"
#include "navbench/node/wire.hpp"
#include "nbmsg/nav_task_t.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace node = navbench::node;

namespace {

struct PlannerInputs {
  node::Bus bus{"navbench-fuzz-planner", "memq://"};
  node::LockstepParticipant participant{bus, "planner-blue", "fuzz", "",
                                        [](const nbmsg::sim_truth_t&) {}};
  std::size_t touched = 0;

  PlannerInputs() {
    // As PlannerNode::onVision: a frame with one impossible value is dropped whole.
    bus.subscribe<nbmsg::vision_frame_t>(
        node::kChannelVision, [this](const nbmsg::vision_frame_t& frame, const std::string&) {
          if (auto problem = node::checkVision(frame)) {
            bus.report().reject("vision_" + problem->kind, problem->detail);
            return;
          }
          for (const auto& d : frame.robots) touched += node::teamFromWire(d.team) ? 1 : 0;
        });
    // The planner queues these until the frame ends (TeamPlanner is not built here).
    bus.subscribe<nbmsg::nav_task_t>(node::kChannelNavTask,
                                     [this](const nbmsg::nav_task_t& task, const std::string&) {
                                       touched += node::teamFromWire(task.team) ? 1 : 0;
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
  static PlannerInputs inputs;
  navbench::fuzz::feed(inputs.bus, navbench::fuzz::plannerChannels(), data, size);
  return 0;
}
