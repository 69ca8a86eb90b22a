#pragma once
// The coach's task sequencer: plays a Scenario against a clock the caller passes in.
// Each step(now_s, robots) returns what to send (placements, navigation tasks, referee
// commands) and the task lifecycle events; the node turns them into LCM messages.
// Nothing here knows about LCM or wall time, so tests drive it with a fake clock.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "navbench/coach/scenario.hpp"

namespace navbench::coach {

struct RobotObservation {
  RobotKey robot;
  Vec2 position_m = Vec2::Zero();
  Vec2 velocity_mps = Vec2::Zero();
};

// What the planner says about one robot in one cycle (only what the coach needs).
struct PlannerReport {
  RobotKey robot;
  std::int64_t task_id = -1;
  bool finished = false;  // state Finish
  Vec2 goal_m = Vec2::Zero();
};

enum class GameState { kHalt, kStop, kRunning };

struct NavOrder {
  std::int64_t task_id = 0;
  RobotKey robot;
  bool cancel = false;
  Pose target;
  bool avoid_defense_areas = true;
  double max_speed_mps = 0.0;
};

enum class TaskEventKind { kStart, kTargetChange, kFinish, kTimeout, kHaltCut, kCancel, kDone };
const char* taskEventName(TaskEventKind kind);

struct TaskEvent {
  double time_s = 0.0;
  std::int64_t task_id = -1;
  TaskEventKind kind = TaskEventKind::kStart;
  RobotKey robot;
  bool measured = true;
  int target_index = 0;
  Vec2 robot_m = Vec2::Zero();
  Pose target;
  std::string detail;
};

struct SetupOrder {
  bool reset = true;
  std::string realism;
  std::vector<RobotPlacement> placements;
  Vec2 ball_m = Vec2::Zero();
};

struct CoachOutput {
  std::optional<SetupOrder> setup;
  std::vector<NavOrder> orders;
  std::vector<RefereeCommand> referee;
  std::vector<TaskEvent> events;
  // the scenario is over (sent once): the node may stop the simulator
  bool done = false;
};

struct CoachConfig {
  // placed robots count as settled when this close to their placement and this slow
  double settle_distance_m = 0.05;
  double settle_speed_mps = 0.05;
  // ... for this long in a row
  double settle_hold_s = 0.1;
  // setup fails when the robots have not settled by then
  double settle_timeout_s = 5.0;
  // a FINISH report counts only if the planner's goal is this close to the current target
  double goal_match_m = 0.01;
  // an attacker counts as arrived when this close to its point and this slow
  double arrived_distance_m = 0.05;
  double arrived_speed_mps = 0.1;
  // A task also ends with Finish when its robot has arrived (as an attacker does: within
  // arrived_distance_m of the target, slower than arrived_speed_mps), not only when its
  // planner reports Finish: for robots driven by a team AI that sends no NAV_TELEMETRY
  // (`navbench serve-ssl`, docs/ssl_protocols.md).
  bool finish_on_arrival = false;
};

struct CoachSummary {
  int finished = 0;
  int timed_out = 0;
  int halt_cut = 0;
  int cancelled = 0;
  int total = 0;  // measured tasks in the scenario
  std::string text() const;
};

// Setup did not settle, or a robot the scenario needs is missing from the observations.
class CoachFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Coach {
 public:
  explicit Coach(Scenario scenario, CoachConfig config = {});
  // The sequencer points into its own scenario.
  Coach(const Coach&) = delete;
  Coach& operator=(const Coach&) = delete;

  void onPlannerReport(const PlannerReport& report);
  // The referee's published game state; a change to HALT from elsewhere cuts tasks too.
  void onGameState(GameState state);

  // One cycle at sim time `now_s` (non-decreasing) with the true robot positions.
  // Throws CoachFailure when setup cannot complete.
  CoachOutput step(double now_s, const std::vector<RobotObservation>& robots);

  bool done() const { return phase_ == Phase::kDone; }
  const CoachSummary& summary() const { return summary_; }
  const Scenario& scenario() const { return scenario_; }
  // Seconds since the run started (after setup); negative during setup.
  double runTime(double now_s) const;

 private:
  enum class Phase { kSetupPending, kSettling, kRunning, kDone };

  struct ActiveTask {
    std::int64_t id = -1;
    RobotKey robot;
    bool measured = true;
    Pose target;
    int target_index = 0;
    double started_s = 0.0;
    double target_issued_s = 0.0;
    double timeout_s = 0.0;
    bool avoid_defense_areas = true;
    bool finish_reported = false;  // planner reported Finish for the current target
    const Task* task = nullptr;    // measured scripted task (changes), else null
  };

  struct Sequence {  // one measured robot's tasks, played in order
    const MeasuredRobot* robot = nullptr;
    std::size_t next = 0;
    std::optional<ActiveTask> active;
  };

  // coach.cpp: setup, the cycle, the referee
  void sendSetup(double now_s, CoachOutput& out);
  void settle(double now_s, CoachOutput& out);
  std::string unsettledRobots() const;
  void startRun(double now_s, CoachOutput& out);
  void runCycle(double now_s, CoachOutput& out);
  void finishScenario(double now_s, CoachOutput& out);
  void applyReferee(double run_s, double now_s, CoachOutput& out);
  void haltCut(double now_s, const std::string& why, CoachOutput& out);
  // coach_tasks.cpp: the measured sequences and the task lifecycle
  void stepSequences(double now_s, CoachOutput& out);
  // coach_obstacles.cpp: swaps and marking
  void stepSwaps(double run_s, double now_s, CoachOutput& out);
  void stepMarking(double now_s, CoachOutput& out);
  // Each attacker's marking point, from where it really is; latches attacker_arrived_.
  // Returns whether every attacker has arrived.
  bool updateAttackers(bool new_wave, std::vector<Vec2>& points);
  // Defender i's task toward `target`; returns whether it is still running.
  bool stepDefender(std::size_t i, const Pose& target, bool new_wave, bool arrived, double now_s,
                    CoachOutput& out);
  // Ends an obstacle robot's running task (if any) and sends it to target_m.
  void reassignObstacle(const RobotKey& robot, const Vec2& target_m, double now_s,
                        const char* reason, CoachOutput& out);
  void startWave(double now_s, CoachOutput& out);
  void issue(ActiveTask& task, double now_s, CoachOutput& out);
  void changeTarget(ActiveTask& task, const Pose& target, double now_s, CoachOutput& out);
  void endTask(ActiveTask& task, TaskEventKind kind, double now_s, const std::string& detail,
               CoachOutput& out);
  bool timedOut(const ActiveTask& task, double now_s) const;
  // The planner reported Finish for the task's current target, or (finish_on_arrival) its
  // robot stands there.
  bool reached(const ActiveTask& task) const;
  void emit(const ActiveTask& task, TaskEventKind kind, double now_s, const std::string& detail,
            CoachOutput& out) const;
  Vec2 positionOf(const RobotKey& robot) const;
  const RobotObservation* observed(const RobotKey& robot) const;
  bool allDone() const;

  Scenario scenario_;
  CoachConfig config_;
  Phase phase_ = Phase::kSetupPending;
  double setup_sent_s_ = 0.0;
  double settled_since_s_ = -1.0;
  double run_start_s_ = 0.0;
  std::int64_t next_task_id_ = 1;
  std::vector<Sequence> sequences_;
  std::size_t next_referee_ = 0;
  GameState game_ = GameState::kRunning;
  bool seen_referee_running_ = false;
  GameState last_referee_state_ = GameState::kRunning;
  bool external_halt_pending_ = false;
  bool halted_externally_ = false;

  // swaps (scene 3)
  std::size_t next_swap_ = 0;
  double next_swap_at_run_s_ = 0.0;
  double last_swap_run_s_ = 0.0;
  std::map<RobotKey, Vec2> homes_;
  std::map<RobotKey, ActiveTask> obstacle_tasks_;

  // marking
  std::size_t wave_ = 0;
  bool wave_active_ = false;
  std::vector<std::optional<ActiveTask>> defender_tasks_;
  // per attacker: reached its wave point once (latched: a later nudge does not undo it)
  std::vector<bool> attacker_arrived_;

  std::map<RobotKey, RobotObservation> robots_;
  std::map<RobotKey, PlannerReport> reports_;
  CoachSummary summary_;
  bool done_sent_ = false;
};

}  // namespace navbench::coach
