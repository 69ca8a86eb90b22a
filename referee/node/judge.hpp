#pragma once
// The node side of the referee, shared by the live loop and --replay so both give the
// same events from the same messages: LCM messages in, library calls, LCM messages out.
// Wire-level checks (team values, robot ids) live here; everything else is the library's.

#include <cstdint>
#include <string>
#include <vector>

#include "navbench/node/bad_input.hpp"
#include "navbench/node/next_frame_queue.hpp"
#include "navbench/referee/config_file.hpp"
#include "navbench/referee/referee.hpp"
#include "navbench/referee/vision_filter.hpp"
#include "nbmsg/game_event_t.hpp"
#include "nbmsg/referee_command_t.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace navbench::referee_node {

// What the referee judges from: exact SIM_TRUTH, or VISION through its own filter.
enum class Input { kTruth, kVision };

// "truth" / "vision"; throws std::invalid_argument naming the bad value.
Input parseInput(const std::string& name);
const char* inputName(Input input);
// The channel the input comes on (SIM_TRUTH or VISION).
const char* inputChannel(Input input);

struct JudgedEvent {
  referee::GameEvent event;
  nbmsg::game_event_t message;
};

nbmsg::game_event_t toMessage(const referee::GameEvent& event, std::int64_t utime);
nbmsg::referee_state_t toMessage(const referee::GameControllerState& state, std::int64_t utime);

// One JSON object (no newline) with every field of the event, in SI units.
std::string toJson(const nbmsg::game_event_t& event);

class Judge {
 public:
  Judge(Input input, const referee::RefereeSettings& settings, node::BadInputReport& report);

  Input input() const { return input_; }

  // SIM_TRUTH: judged in truth mode; ignored (empty) in vision mode.
  std::vector<JudgedEvent> onTruth(const nbmsg::sim_truth_t& truth);
  // VISION: filtered and judged in vision mode, at the frame's capture time; ignored in
  // truth mode.
  std::vector<JudgedEvent> onVision(const nbmsg::vision_frame_t& vision);
  // REFEREE_COMMAND: HALT / STOP / START at the command's utime. It takes effect from the
  // first frame stamped after it: in lockstep a command sent during frame k may reach the
  // referee before or after it judges frame k, and deferring it to frame k+1 removes that
  // race, live and in --replay alike.
  void onCommand(const nbmsg::referee_command_t& command);

  // The game state, stamped with `utime` (the frame it follows).
  nbmsg::referee_state_t state(std::int64_t utime) const;

  long framesJudged() const { return frames_judged_; }
  long eventsFound() const { return events_found_; }

 private:
  std::vector<JudgedEvent> judge(const referee::RefereeFrame& frame, std::int64_t utime,
                                 const std::string& where);
  // False (and a report) for a team other than BLUE/YELLOW or an id outside
  // 0..max_robots_per_team-1.
  bool robotKey(std::int8_t team, std::int16_t id, const std::string& where, RobotKey& key);
  void reportRejections(const std::vector<referee::Rejection>& rejections,
                        const std::string& where);
  void applyCommand(const nbmsg::referee_command_t& command);
  // Applies the queued commands stamped before frame_utime, in arrival order.
  void applyCommandsBefore(std::int64_t frame_utime);

  node::NextFrameQueue<nbmsg::referee_command_t> pending_commands_;

  Input input_;
  int max_robots_per_team_;
  referee::Referee referee_;
  referee::VisionFilter filter_;
  node::BadInputReport& report_;
  long frames_judged_ = 0;
  long events_found_ = 0;
};

}  // namespace navbench::referee_node
