// navbench-sim: the simulator process. Converts LCM messages to and from the navbench_sim
// library's types and runs the frame loop, in lockstep (default) or real time. The pieces
// (options, lockstep barrier and waits, message conversion, inputs, summary) live in
// this directory, each with its test. Protocol: docs/lockstep.md. Channels:
// docs/lcm_channels.md. Parameters: docs/simulator.md.

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>

#include "lockstep_barrier.hpp"
#include "lockstep_wait.hpp"
#include "navbench/common/params.hpp"
#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/multicast_socket.hpp"
#include "navbench/node/param_options.hpp"
#include "navbench/node/udp_queues.hpp"
#include "navbench/sim/config.hpp"
#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"
#include "nbmsg/process_status_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/sync_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "run_summary.hpp"
#include "sim_inputs.hpp"
#include "sim_messages.hpp"
#include "sim_options.hpp"

namespace nb = navbench;
namespace sim = navbench::sim;
namespace node = navbench::node;
namespace simnode = navbench::simnode;
namespace params = navbench::params;
using Clock = std::chrono::steady_clock;
using nbmsg::process_status_t;

namespace {

constexpr const char* kProgram = "navbench-sim";
constexpr const char* kVersion = "0.1.0";
// The vision noise has its own stream, mixed from the world's seed.
constexpr std::uint64_t kVisionSeedMix = 0x9E3779B97F4A7C15ULL;
constexpr std::int64_t kHeartbeatFrames = 600;

enum ExitCode { kOk = 0, kUsage = 1, kDeadlineMissed = 3, kNotReady = 4 };

// The UDP ports the run's bus uses: its own, and its uplink's when it is split.
std::vector<int> busPorts(const std::string& lcm_url) {
  std::vector<int> ports = {node::lcmPortFromUrl(node::resolvedBusUrl(lcm_url))};
  const std::string uplink = node::uplinkUrlFromEnvironment();
  if (!uplink.empty()) ports.push_back(node::lcmPortFromUrl(uplink));
  return ports;
}

class SimNode {
 public:
  SimNode(simnode::RunSettings run, const sim::SimConfig& config, params::Node overrides)
      : run_(std::move(run)),
        overrides_(std::move(overrides)),
        config_hash_(params::configHash(config)),
        bus_(kProgram, run_.lcm_url),
        world_(config.world),
        vision_(config.vision, config.world.seed ^ kVisionSeedMix),
        barrier_(run_.participants),
        drops_(busPorts(run_.lcm_url)) {
    subscribe();
  }

  int run() {
    wall_start_ = Clock::now();
    if (run_.lockstep) {
      // Only a signal ends the handshake; a SIM_CONTROL stop takes effect in the loop.
      const simnode::WaitClock handshake = clock([] { return node::stopRequested(); });
      if (auto failure = simnode::waitForReady(barrier_, handshake, run_.ready_timeout, [this] {
            publishStatus(process_status_t::STATE_READY, "waiting for participants");
          })) {
        return finish(kNotReady, *failure);
      }
    }
    publishStatus(process_status_t::STATE_HEARTBEAT, "running");
    while (bus_.handleFor(0) > 0) {
    }
    return loop();
  }

 private:
  void subscribe() {
    // On the wall clock nothing waits for a SYNC: the participants' SYNCs are not bad
    // input there, and counting them (about 240 a second) hid the real rejections.
    if (run_.lockstep) {
      bus_.subscribe<nbmsg::sync_t>(
          node::kChannelSync, [this](const nbmsg::sync_t& msg, const std::string&) {
            if (!barrier_.onSync(msg.participant, msg.frame_number)) {
              // not a lockstep participant of this run: counted
              bus_.report().reject("sync_unknown_participant",
                                   "SYNC from '" + msg.participant + "', which is no participant");
            }
          });
    }
    // The uplink's copies on a split bus: the simulator then reads nothing of the bus, so
    // its own frames and the others' outputs never wake it (docs/lockstep.md).
    bus_.subscribeStatusOnUplink<process_status_t>(
        [this](const process_status_t& msg, const std::string&) {
          if (msg.state == process_status_t::STATE_READY) barrier_.onReady(msg.participant);
        });
    bus_.subscribe<nbmsg::team_commands_t>(
        "COMMANDS_(BLUE|YELLOW)",
        [this](const nbmsg::team_commands_t& msg, const std::string& channel) {
          simnode::submitCommands(world_, msg, channel, bus_.report());
        });
    bus_.subscribe<nbmsg::sim_control_t>(
        node::kChannelSimControl, [this](const nbmsg::sim_control_t& msg, const std::string&) {
          const auto realism_for = [this](const std::string& preset) {
            // the run's explicit vision parameters stay on top of a preset named later
            return sim::configureSim(preset, overrides_).vision;
          };
          if (simnode::applyControl(world_, vision_, msg, realism_for, bus_.report())) {
            stop_requested_ = true;
          }
        });
  }

  simnode::WaitClock clock(std::function<bool()> stopped) {
    return {[] { return Clock::now(); }, [this](int timeout_ms) { bus_.handleFor(timeout_ms); },
            std::move(stopped)};
  }
  simnode::WaitClock clock() {
    return clock([this] { return stopped(); });
  }
  bool stopped() const { return node::stopRequested() || stop_requested_; }

  int loop() {
    auto next_wall_frame = Clock::now();
    while (!stopped()) {
      const sim::WorldState state = world_.state();
      if (run_.duration_s > 0.0 && state.time_s >= run_.duration_s - 1e-9) break;
      publishFrame(state);
      if (run_.lockstep) {
        if (auto failure = simnode::waitForSyncs(barrier_, state.frame, clock(), run_.deadline)) {
          return finish(kDeadlineMissed, *failure);
        }
      } else {
        next_wall_frame +=
            std::chrono::microseconds(static_cast<long long>(world_.frameDurationSeconds() * 1e6));
        simnode::pumpUntil(clock(), next_wall_frame);
      }
      if (frames_published_ % kHeartbeatFrames == 0) {
        publishStatus(process_status_t::STATE_HEARTBEAT, "running");
      }
      if (stop_requested_) break;
      world_.stepFrame();
    }
    return finish(kOk, node::stopRequested() ? "stop signal" : "done");
  }

  void publishFrame(const sim::WorldState& state) {
    if (auto frame = vision_.observe(state)) {
      bus_.publish(node::kChannelVision, simnode::visionMessage(*frame, state.frame));
    }
    // SIM_TRUTH closes the frame: participants sync after it (docs/lockstep.md).
    bus_.publish(node::kChannelTruth, simnode::truthMessage(state));
    ++frames_published_;
  }

  void publishStatus(std::int8_t state, const std::string& detail) {
    bus_.publish(node::kChannelStatus,
                 node::makeStatus(node::kSimulatorName, state, kVersion, config_hash_, detail,
                                  nb::secondsToUtime(world_.timeSeconds()), bus_.report()));
  }

  int finish(int code, const std::string& reason) {
    simnode::RunSummary summary;
    summary.exit_code = code;
    summary.reason = reason;
    summary.frames = frames_published_;
    summary.sim_time_s = world_.timeSeconds();
    summary.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
    summary.rejected = bus_.report().counts();
    summary.bus_drops = drops_.sinceStart();
    publishStatus(code == kOk ? process_status_t::STATE_STOPPING : process_status_t::STATE_FAILED,
                  reason);
    if (code != kOk) std::cerr << kProgram << ": run failed: " << reason << std::endl;
    if (summary.bus_drops > 0) {
      std::cerr << kProgram << ": warning: the kernel dropped " << summary.bus_drops
                << " datagrams on the bus during the run; the log may be incomplete" << std::endl;
    }
    std::cerr << kProgram << ": " << simnode::summaryLine(summary) << "\n"
              << bus_.report().summary();
    if (!run_.summary_path.empty()) {
      std::ofstream(run_.summary_path) << simnode::summaryJson(summary);
    }
    return code;
  }

  simnode::RunSettings run_;
  params::Node overrides_;
  std::string config_hash_;
  node::Bus bus_;
  sim::World world_;
  sim::VisionModel vision_;
  simnode::LockstepBarrier barrier_;
  node::UdpDrops drops_;
  bool stop_requested_ = false;
  std::int64_t frames_published_ = 0;
  Clock::time_point wall_start_;
};

}  // namespace

int main(int argc, char** argv) {
  node::Args args(kProgram,
                  "The navbench SSL simulator: ODE physics, noisy delayed 60 Hz vision,\n"
                  "velocity commands with actuation delay. Lockstep by default.\n"
                  "Parameters: the --realism preset, then --params, then the shorthands\n"
                  "(--vmax, ...), then each --set; --print-defaults lists them all.");
  simnode::declareSimOptions(args);
  try {
    if (!args.parse(argc, argv)) return kOk;
    simnode::RunSettings run = simnode::runSettings(args);
    params::Node overrides = simnode::simOverrides(args);
    const sim::SimConfig config = sim::configureSim(run.realism_preset, overrides);
    if (node::printDefaultsRequested(args)) {
      std::cout << "# navbench-sim parameters (--realism " << run.realism_preset
                << " preset, then --params, the shorthands and --set)\n"
                << params::defaultsYaml(config);
      return kOk;
    }
    node::installStopSignals();
    SimNode sim_node(std::move(run), config, std::move(overrides));
    return sim_node.run();
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return kUsage;
  }
}
