// navbench-fuzz-sim: navbench-sim's input path. The simulator's handlers live in its main
// file and act on the World; this target drives its four subscriptions (same channels,
// same types) through Bus, i.e. the decode guards every message of the node passes.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/wire.hpp"
#include "nbmsg/process_status_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/sync_t.hpp"
#include "nbmsg/team_commands_t.hpp"

namespace node = navbench::node;

namespace {

struct SimInputs {
  node::Bus bus{"navbench-fuzz-sim", "memq://"};
  std::size_t touched = 0;  // keeps the handlers' reads from being optimised away

  SimInputs() {
    bus.subscribe<nbmsg::sync_t>(node::kChannelSync,
                                 [this](const nbmsg::sync_t& msg, const std::string&) {
                                   touched += msg.participant.size();
                                 });
    bus.subscribe<nbmsg::process_status_t>(
        node::kChannelStatus, [this](const nbmsg::process_status_t& msg, const std::string&) {
          touched += msg.participant.size() + msg.counter_names.size();
        });
    bus.subscribe<nbmsg::team_commands_t>(
        "COMMANDS_(BLUE|YELLOW)", [this](const nbmsg::team_commands_t& msg, const std::string&) {
          if (!node::teamFromWire(msg.team)) return;
          for (const auto& command : msg.commands)
            touched += static_cast<std::size_t>(command.frame);
        });
    bus.subscribe<nbmsg::sim_control_t>(
        node::kChannelSimControl, [this](const nbmsg::sim_control_t& msg, const std::string&) {
          touched += msg.realism.size() + msg.placements.size();
        });
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // One bus for the whole run, as in a node: each kind of rejection prints once.
  static SimInputs inputs;
  navbench::fuzz::feed(inputs.bus, navbench::fuzz::simChannels(), data, size);
  return 0;
}
