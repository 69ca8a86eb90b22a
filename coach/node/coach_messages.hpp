#pragma once
// The coach's messages: SIM_TRUTH, NAV_TELEMETRY and REFEREE into the navbench::coach
// library's inputs, and its outputs (setup, referee commands, navigation tasks, task
// events, the stop request) as SIM_CONTROL, REFEREE_COMMAND, NAV_TASK and TASK_EVENT.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "navbench/coach/coach.hpp"
#include "nbmsg/nav_task_t.hpp"
#include "nbmsg/nav_telemetry_batch_t.hpp"
#include "nbmsg/nav_telemetry_t.hpp"
#include "nbmsg/referee_command_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/task_event_t.hpp"

namespace navbench::coachnode {

/// The robots of a SIM_TRUTH frame; robots of an unknown team are left out.
std::vector<coach::RobotObservation> observationsFrom(const nbmsg::sim_truth_t& truth);
/// What the coach needs of one (checked) robot of a NAV_TELEMETRY batch.
coach::PlannerReport reportFrom(const nbmsg::nav_telemetry_t& msg);
/// REFEREE's game state; nullopt for an unknown one (the caller reports it).
std::optional<coach::GameState> gameStateFrom(std::int8_t game_state);

/// Setup: reset, realism, every placement and the ball.
nbmsg::sim_control_t setupMessage(const coach::SetupOrder& setup, std::int64_t utime,
                                  std::int64_t seq);
/// The request that ends the simulator's run.
nbmsg::sim_control_t stopMessage(std::int64_t utime, std::int64_t seq);
nbmsg::referee_command_t refereeMessage(coach::RefereeCommand command, std::int64_t utime);
nbmsg::nav_task_t navTaskMessage(const coach::NavOrder& order, std::int64_t utime);
nbmsg::task_event_t taskEventMessage(const coach::TaskEvent& event, const std::string& scenario);

}  // namespace navbench::coachnode
