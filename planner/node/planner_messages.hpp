#pragma once
// The planner's outgoing message: one NAV_TELEMETRY batch per cycle from the TeamPlanner's
// RobotCycles, with each robot's plan samples and the obstacles its strategy planned with.

#include <cstdint>
#include <string>
#include <vector>

#include "navbench/common/types.hpp"
#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/team_planner.hpp"
#include "nbmsg/nav_obstacle_t.hpp"
#include "nbmsg/nav_telemetry_batch_t.hpp"
#include "nbmsg/nav_telemetry_t.hpp"

namespace navbench::planner_node {

/// A plan longer than this is thinned evenly (its start and end kept).
constexpr std::size_t kMaxSamples = 400;

/// What the cycle carries besides the robots: the frame it answered and who planned.
struct CycleStamp {
  std::int64_t utime = 0;         ///< sim time of the vision frame, us
  std::int64_t vision_frame = 0;  ///< its frame_number
  Team team = Team::kBlue;
  std::string strategy;
};

std::int8_t wirePlanStatus(planner::PlanStatus status);

/// Every obstacle of `set` as the wire has it (inflated, t = 0 now), in the set's order:
/// static circles, rectangles, moving circles, planned circles.
std::vector<nbmsg::nav_obstacle_t> wireObstacles(const planner::ObstacleSet& set);

/// One robot's telemetry of this cycle.
nbmsg::nav_telemetry_t telemetryMessage(const planner::RobotCycle& cycle, const CycleStamp& stamp);

/// The batch of every cycle with telemetry (robots with a task), in `cycles` order; no
/// robot at all when none has a task.
nbmsg::nav_telemetry_batch_t telemetryBatch(const std::vector<planner::RobotCycle>& cycles,
                                            const CycleStamp& stamp);

}  // namespace navbench::planner_node
