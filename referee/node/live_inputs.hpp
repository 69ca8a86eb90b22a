#pragma once
// The referee's live inputs besides SIM_TRUTH (which its LockstepParticipant delivers):
// VISION in vision mode, each frame checked whole before the judge sees it, and
// REFEREE_COMMAND. One function, so navbench-referee and its fuzz target
// (test/fuzz/fuzz_referee.cpp) run the same wiring.

#include <functional>
#include <vector>

#include "judge.hpp"
#include "navbench/node/bus.hpp"

namespace navbench::referee_node {

using PublishEvents = std::function<void(const std::vector<JudgedEvent>&)>;

void subscribeLiveInputs(node::Bus& bus, Judge& judge, const PublishEvents& publish);

}  // namespace navbench::referee_node
