#pragma once
// The simulator's incoming messages as library calls: COMMANDS_BLUE / COMMANDS_YELLOW into
// World::submitCommand, SIM_CONTROL into reset, realism, placements and the ball. Every
// refusal is counted in the BadInputReport (a value, not an exception: bad input is
// expected on a bus), with the same kinds the lockstep tests count.

#include <functional>
#include <string>

#include "navbench/node/bad_input.hpp"
#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/team_commands_t.hpp"

namespace navbench::simnode {

/// Submits one COMMANDS_* message arriving on `channel`. Rejected: a team that is not the
/// channel's (the whole message), an unknown command frame, what World refuses.
void submitCommands(sim::World& world, const nbmsg::team_commands_t& msg,
                    const std::string& channel, node::BadInputReport& report);

/// The sensor configuration for a realism preset named in SIM_CONTROL; throws
/// std::invalid_argument for an unknown one.
using RealismFor = std::function<sim::RealismConfig(const std::string& preset)>;

/// Applies one SIM_CONTROL in order: reset (world and vision history), realism, robot
/// placements and removals, the ball. Returns true when it asks the simulator to stop.
bool applyControl(sim::World& world, sim::VisionModel& vision, const nbmsg::sim_control_t& msg,
                  const RealismFor& realism_for, node::BadInputReport& report);

}  // namespace navbench::simnode
