#pragma once
// The SSL gateway's and converter's bus boundary: navbench's LCM messages <-> the ssl
// library's value types. Nothing else in ssl/ sees an nbmsg type.

#include <optional>
#include <vector>

#include "navbench/ssl/referee.hpp"
#include "navbench/ssl/task_out.hpp"
#include "navbench/ssl/types.hpp"
#include "nbmsg/game_event_t.hpp"
#include "nbmsg/nav_task_t.hpp"
#include "nbmsg/referee_command_t.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace navbench::ssl::lcm_convert {

/// A VISION message that node::checkVision accepted.
VisionFrame visionFrame(const nbmsg::vision_frame_t& msg);
/// `sim_frame` is the frame_number (an SSL source has no physics frames).
nbmsg::vision_frame_t visionMessage(const VisionFrame& frame);

nbmsg::team_commands_t commandsMessage(const TeamCommands& commands, std::int64_t utime,
                                       std::int64_t vision_frame);
/// A COMMANDS message, or the problem that makes it unusable (team, frame or number).
std::optional<TeamCommands> teamCommands(const nbmsg::team_commands_t& msg, Team channel_team,
                                         std::vector<Problem>& problems);

nbmsg::sim_control_t simControlMessage(const SimControl& control, std::int64_t utime,
                                       std::int64_t seq);
/// A SIM_CONTROL message; the realism preset, which an external simulator has no use for,
/// is reported in `problems` as unsupported. `stop` is not the simulator's: --client ends
/// the run on it (the caller reads msg.stop).
SimControl simControl(const nbmsg::sim_control_t& msg, std::vector<Problem>& problems);

nbmsg::referee_command_t refereeCommandMessage(GameCommand command, std::int64_t utime);

/// A NAV_TASK for the task board, or the problem that makes it unusable (team, action, a
/// non-finite target).
std::optional<TaskOrder> taskOrder(const nbmsg::nav_task_t& msg, std::vector<Problem>& problems);

std::optional<RefereeSnapshot> refereeSnapshot(const nbmsg::referee_state_t& msg);
std::optional<Foul> foul(const nbmsg::game_event_t& msg);

}  // namespace navbench::ssl::lcm_convert
