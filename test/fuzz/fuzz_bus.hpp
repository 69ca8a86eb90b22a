#pragma once
// What every decoder fuzz target shares: a real navbench::node::Bus on LCM's in-process
// memq:// provider (no socket, so no multicast and nothing leaves the process), and the
// rule that turns one fuzz input into one message: the first byte picks the channel from
// the target's list, the rest is the payload. The payload then travels the nodes' own
// path: LCM's receive buffer, Bus's typed subscription (decodeMessage with the string
// length pre-check, the negative-utime check) and the handlers the node registers.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "navbench/node/bus.hpp"

namespace navbench::fuzz {

// One channel a node subscribes to, and the bus type it expects there (the type name
// picks the seed sample, test/lcm_samples.hpp).
struct FuzzChannel {
  const char* channel;
  const char* type_name;
};

// The channel lists of the four nodes, as their subscriptions have them
// (docs/lcm_channels.md). Seeds and targets both read these.
inline const std::vector<FuzzChannel>& simChannels() {
  static const std::vector<FuzzChannel> channels = {{"SYNC", "sync_t"},
                                                    {"PROCESS_STATUS", "process_status_t"},
                                                    {"COMMANDS_BLUE", "team_commands_t"},
                                                    {"COMMANDS_YELLOW", "team_commands_t"},
                                                    {"SIM_CONTROL", "sim_control_t"}};
  return channels;
}
inline const std::vector<FuzzChannel>& plannerChannels() {
  static const std::vector<FuzzChannel> channels = {{"VISION", "vision_frame_t"},
                                                    {"SIM_TRUTH", "sim_truth_t"},
                                                    {"PROCESS_STATUS", "process_status_t"},
                                                    {"NAV_TASK", "nav_task_t"},
                                                    {"REFEREE", "referee_state_t"}};
  return channels;
}
inline const std::vector<FuzzChannel>& refereeChannels() {
  static const std::vector<FuzzChannel> channels = {{"SIM_TRUTH", "sim_truth_t"},
                                                    {"PROCESS_STATUS", "process_status_t"},
                                                    {"REFEREE_COMMAND", "referee_command_t"},
                                                    {"VISION", "vision_frame_t"}};
  return channels;
}
inline const std::vector<FuzzChannel>& coachChannels() {
  static const std::vector<FuzzChannel> channels = {{"SIM_TRUTH", "sim_truth_t"},
                                                    {"PROCESS_STATUS", "process_status_t"},
                                                    {"NAV_TELEMETRY", "nav_telemetry_batch_t"},
                                                    {"REFEREE", "referee_state_t"}};
  return channels;
}

// Publishes the payload on the picked channel and handles everything that is queued
// (the handlers may publish in turn, e.g. a participant's SYNC).
inline void feed(node::Bus& bus, const std::vector<FuzzChannel>& channels, const std::uint8_t* data,
                 std::size_t size) {
  if (size == 0) return;
  const FuzzChannel& pick = channels[data[0] % channels.size()];
  bus.publishBytes(pick.channel, data + 1, static_cast<unsigned int>(size - 1));
  while (bus.handleFor(0) > 0) {
  }
}

}  // namespace navbench::fuzz
