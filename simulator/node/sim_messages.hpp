#pragma once
// The simulator's outgoing messages: the library's WorldState and VisionFrame as
// SIM_TRUTH and VISION (docs/lcm_channels.md).

#include <cstdint>

#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace navbench::simnode {

nbmsg::sim_truth_t truthMessage(const sim::WorldState& state);
/// `sim_frame` is the simulator frame the vision frame is sent in.
nbmsg::vision_frame_t visionMessage(const sim::VisionFrame& frame, std::int64_t sim_frame);

}  // namespace navbench::simnode
