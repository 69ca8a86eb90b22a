#include "navbench/node/lockstep.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iostream>
#include <stdexcept>

#include "navbench/node/validate.hpp"
#include "nbmsg/sync_t.hpp"

namespace navbench::node {

const char* const kChannelVision = "VISION";
const char* const kChannelTruth = "SIM_TRUTH";
const char* const kChannelSync = "SYNC";
const char* const kChannelStatus = "PROCESS_STATUS";
const char* const kChannelSimControl = "SIM_CONTROL";
const char* const kChannelCommandsBlue = "COMMANDS_BLUE";
const char* const kChannelCommandsYellow = "COMMANDS_YELLOW";
const char* const kChannelNavTask = "NAV_TASK";
const char* const kChannelNavTelemetry = "NAV_TELEMETRY";
const char* const kChannelReferee = "REFEREE";
const char* const kChannelRefereeCommand = "REFEREE_COMMAND";
const char* const kChannelGameEvent = "GAME_EVENT";
const char* const kChannelTaskEvent = "TASK_EVENT";
const char* const kSimulatorName = "sim";

namespace {
std::atomic<bool> g_stop{false};
void onStopSignal(int) { g_stop.store(true); }
}  // namespace

void installStopSignals() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stopRequested() { return g_stop.load(); }

void declareTickOptions(Args& args) {
  args.option("tick", "truth",
              "what closes a frame: truth (SIM_TRUTH, lockstep with navbench-sim) or vision "
              "(every VISION frame: real time on an external simulator, no SYNC)");
  args.option("tick-owner", kSimulatorName,
              "the participant whose STOPPING or FAILED ends the run (--tick vision: the "
              "process that publishes VISION, e.g. ssl-gateway)");
}

TickSource tickSource(const Args& args) {
  TickSource source;
  const std::string kind = args.str("tick");
  if (kind == "vision") {
    source.kind = TickKind::kVision;
  } else if (kind != "truth") {
    throw std::invalid_argument("--tick must be truth or vision, not '" + kind + "'");
  }
  source.owner = args.str("tick-owner");
  if (source.owner.empty()) throw std::invalid_argument("--tick-owner needs a participant name");
  return source;
}

LockstepParticipant::LockstepParticipant(
    Bus& bus, std::string name, std::string version, std::string config_hash,
    std::function<void(const nbmsg::sim_truth_t&)> on_frame_end)
    : LockstepParticipant(bus, std::move(name), std::move(version), std::move(config_hash),
                          TickSource{},
                          [on_truth = std::move(on_frame_end)](const FrameTick& tick) {
                            if (on_truth && tick.truth != nullptr) on_truth(*tick.truth);
                          }) {}

LockstepParticipant::LockstepParticipant(Bus& bus, std::string name, std::string version,
                                         std::string config_hash, TickSource source,
                                         std::function<void(const FrameTick&)> on_frame_end)
    : bus_(bus),
      name_(std::move(name)),
      version_(std::move(version)),
      config_hash_(std::move(config_hash)),
      source_(std::move(source)),
      on_frame_end_(std::move(on_frame_end)) {
  if (source_.kind == TickKind::kTruth) {
    bus_.subscribe<nbmsg::sim_truth_t>(
        kChannelTruth,
        [this](const nbmsg::sim_truth_t& truth, const std::string&) { onTruth(truth); });
  } else {
    bus_.subscribe<nbmsg::vision_frame_t>(
        kChannelVision,
        [this](const nbmsg::vision_frame_t& vision, const std::string&) { onVision(vision); });
  }
  bus_.subscribe<nbmsg::process_status_t>(
      kChannelStatus, [this](const nbmsg::process_status_t& status, const std::string&) {
        if (status.participant != source_.owner) return;
        if (status.state == nbmsg::process_status_t::STATE_STOPPING) sim_gone_ = true;
        if (status.state == nbmsg::process_status_t::STATE_FAILED) {
          sim_gone_ = true;
          sim_failed_ = true;
        }
      });
}

void LockstepParticipant::onTruth(const nbmsg::sim_truth_t& truth) {
  // A corrupt frame tick is dropped whole: acting on it would publish a SYNC for a frame
  // the simulator never sent and break the lockstep.
  if (auto problem = checkTruth(truth)) {
    bus_.report().reject("truth_" + problem->kind, problem->detail);
    return;
  }
  started_ = true;
  last_utime_ = truth.utime;
  FrameTick tick;
  tick.utime = truth.utime;
  tick.frame_number = truth.frame_number;
  tick.truth = &truth;
  if (on_frame_end_) on_frame_end_(tick);
  nbmsg::sync_t sync;
  sync.utime = truth.utime;
  sync.frame_number = truth.frame_number;
  sync.participant = name_;
  bus_.publish(kChannelSync, sync);
  ++frames_handled_;
}

void LockstepParticipant::onVision(const nbmsg::vision_frame_t& vision) {
  if (checkVision(vision)) return;  // the node's own VISION handler reports it
  // Inputs are applied by the stamp of the frame they were sent in (NextFrameQueue): a
  // tick that does not move time forward would apply nothing, or apply out of order.
  if (started_ && vision.utime <= last_utime_) {
    bus_.report().reject("tick_vision_out_of_order",
                         "VISION frame " + std::to_string(vision.frame_number) + " at utime " +
                             std::to_string(vision.utime) + " is not after the last tick (" +
                             std::to_string(last_utime_) + ")");
    return;
  }
  started_ = true;
  last_utime_ = vision.utime;
  FrameTick tick;
  tick.utime = vision.utime;
  tick.frame_number = vision.frame_number;
  tick.vision = &vision;
  if (on_frame_end_) on_frame_end_(tick);
  ++frames_handled_;
}

nbmsg::process_status_t makeStatus(const std::string& participant, std::int8_t state,
                                   const std::string& version, const std::string& config_hash,
                                   const std::string& detail, std::int64_t utime,
                                   const BadInputReport& report) {
  nbmsg::process_status_t status;
  status.utime = utime;
  status.participant = participant;
  status.state = state;
  status.version = version;
  status.config_hash = config_hash;
  status.pid = static_cast<int32_t>(getpid());
  status.detail = detail;
  for (const auto& [kind, count] : report.counts()) {
    status.counter_names.push_back(kind);
    status.counter_values.push_back(count);
  }
  status.num_counters = static_cast<int16_t>(status.counter_names.size());
  return status;
}

void LockstepParticipant::publishStatus(std::int8_t state, const std::string& detail) {
  bus_.publish(kChannelStatus, makeStatus(name_, state, version_, config_hash_, detail, last_utime_,
                                          bus_.report()));
}

int LockstepParticipant::run(std::chrono::milliseconds idle_timeout) {
  using Clock = std::chrono::steady_clock;
  auto last_ready = Clock::now() - std::chrono::seconds(1);
  auto last_activity = Clock::now();
  std::int64_t seen_frames = frames_handled_;
  while (!stopRequested() && !sim_gone_) {
    const auto now = Clock::now();
    if (!started_ && now - last_ready >= std::chrono::milliseconds(100)) {
      publishStatus(nbmsg::process_status_t::STATE_READY, "waiting for the first frame");
      last_ready = now;
    }
    bus_.handleFor(50);
    if (frames_handled_ != seen_frames) {
      seen_frames = frames_handled_;
      last_activity = Clock::now();
    } else if (started_ && Clock::now() - last_activity > idle_timeout) {
      std::cerr << bus_.program() << " (" << name_ << "): no frame from the simulator for "
                << idle_timeout.count() << " ms; leaving" << std::endl;
      publishStatus(nbmsg::process_status_t::STATE_STOPPING, "simulator silent");
      return 2;
    }
  }
  publishStatus(nbmsg::process_status_t::STATE_STOPPING,
                sim_failed_ ? "simulator failed" : "stopped");
  return sim_failed_ ? 2 : 0;
}

}  // namespace navbench::node
