#include "live_inputs.hpp"

#include <string>

#include "navbench/node/lockstep.hpp"
#include "navbench/node/validate.hpp"

namespace navbench::referee_node {

void subscribeLiveInputs(node::Bus& bus, Judge& judge, const PublishEvents& publish) {
  if (judge.input() == Input::kVision) {
    bus.subscribe<nbmsg::vision_frame_t>(
        node::kChannelVision,
        [&bus, &judge, publish](const nbmsg::vision_frame_t& vision, const std::string&) {
          if (auto problem = node::checkVision(vision)) {
            bus.report().reject("vision_" + problem->kind, problem->detail);
            return;
          }
          publish(judge.onVision(vision));
        });
  }
  bus.subscribe<nbmsg::referee_command_t>(
      node::kChannelRefereeCommand, [&judge](const nbmsg::referee_command_t& command,
                                             const std::string&) { judge.onCommand(command); });
}

}  // namespace navbench::referee_node
