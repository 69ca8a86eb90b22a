#pragma once
// The participant side of the lockstep protocol (docs/lockstep.md):
//   1. announce READY on PROCESS_STATUS every 100 ms until the first SIM_TRUTH arrives
//      (LCM has no discovery: a READY sent before the simulator subscribed is lost);
//   2. per frame: handle the frame's messages, publish outputs, then SYNC(frame);
//      SIM_TRUTH is the last message the simulator sends for a frame;
//   3. leave when the simulator announces STOPPING or FAILED.
// A participant of a real-time run on an external simulator, which sends no SIM_TRUTH,
// closes its frames on VISION instead (TickKind::kVision, docs/lockstep.md "Frame ticks"):
// no SYNC, and the run ends when the process that publishes VISION says so.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "nbmsg/process_status_t.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace navbench::node {

extern const char* const kChannelVision;
extern const char* const kChannelTruth;
extern const char* const kChannelSync;
extern const char* const kChannelStatus;
extern const char* const kChannelSimControl;
extern const char* const kChannelCommandsBlue;
extern const char* const kChannelCommandsYellow;
extern const char* const kChannelNavTask;
extern const char* const kChannelNavTelemetry;
extern const char* const kChannelReferee;
extern const char* const kChannelRefereeCommand;
extern const char* const kChannelGameEvent;
extern const char* const kChannelTaskEvent;
extern const char* const kSimulatorName;

// Installs SIGINT/SIGTERM handlers that set a flag instead of killing the process, so
// nodes close their logs and say goodbye.
void installStopSignals();
bool stopRequested();

// A PROCESS_STATUS message with this process's pid and rejected-input counters.
nbmsg::process_status_t makeStatus(const std::string& participant, std::int8_t state,
                                   const std::string& version, const std::string& config_hash,
                                   const std::string& detail, std::int64_t utime,
                                   const BadInputReport& report);

// What closes a participant's frame.
enum class TickKind {
  kTruth,   // SIM_TRUTH(k), the simulator's last message of frame k; SYNC(k) follows
  kVision,  // every VISION frame (real time on an external simulator: no SIM_TRUTH, no SYNC)
};

struct TickSource {
  TickKind kind = TickKind::kTruth;
  // The participant whose PROCESS_STATUS STOPPING or FAILED ends the run: the simulator,
  // or in a vision-ticked run the process that publishes VISION.
  std::string owner = kSimulatorName;
};

// One closed frame. Exactly one of `truth` and `vision` is set (valid during the call).
struct FrameTick {
  std::int64_t utime = 0;  // sim time of the closing message, us
  std::int64_t frame_number = 0;
  const nbmsg::sim_truth_t* truth = nullptr;
  const nbmsg::vision_frame_t* vision = nullptr;
};

// --tick truth|vision and --tick-owner NAME, the same in every node.
void declareTickOptions(Args& args);
// Throws std::invalid_argument naming a bad --tick value.
TickSource tickSource(const Args& args);

class LockstepParticipant {
 public:
  // `on_frame_end(truth)` runs when SIM_TRUTH(k) arrives, before SYNC(k) is sent.
  LockstepParticipant(Bus& bus, std::string name, std::string version, std::string config_hash,
                      std::function<void(const nbmsg::sim_truth_t&)> on_frame_end);
  // `on_frame_end(tick)` runs for every frame `source` closes: after SIM_TRUTH(k) and before
  // SYNC(k), or after every VISION frame. Construct it after the node's own VISION
  // subscription: LCM calls a channel's handlers in subscription order, so the node has
  // taken the frame in when its tick runs. A VISION frame that node::checkVision rejects,
  // or one not later than the previous tick, closes no frame (the node's own handler
  // reports the first; the second is counted as tick_vision_out_of_order).
  LockstepParticipant(Bus& bus, std::string name, std::string version, std::string config_hash,
                      TickSource source, std::function<void(const FrameTick&)> on_frame_end);

  // Runs the loop until the simulator stops, a stop signal arrives, or `idle_timeout`
  // passes without any frame after the start (the simulator died). Returns an exit code:
  // 0 for a clean stop, 2 when the simulator vanished or failed.
  int run(std::chrono::milliseconds idle_timeout = std::chrono::milliseconds(10000));

  // Publishes PROCESS_STATUS with this participant's counters.
  void publishStatus(std::int8_t state, const std::string& detail);

  std::int64_t framesHandled() const { return frames_handled_; }
  std::int64_t lastUtime() const { return last_utime_; }
  const TickSource& tickSource() const { return source_; }

 private:
  void onTruth(const nbmsg::sim_truth_t& truth);
  void onVision(const nbmsg::vision_frame_t& vision);

  Bus& bus_;
  std::string name_;
  std::string version_;
  std::string config_hash_;
  TickSource source_;
  std::function<void(const FrameTick&)> on_frame_end_;
  bool started_ = false;
  bool sim_gone_ = false;
  bool sim_failed_ = false;
  std::int64_t frames_handled_ = 0;
  std::int64_t last_utime_ = 0;
};

}  // namespace navbench::node
