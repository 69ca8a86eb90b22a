#pragma once
// The simulator's waits: for every participant's READY, for every SYNC of a frame, and
// for the next frame in real time. The clock and the bus pump are passed in (the node
// passes steady_clock and Bus::handleFor, tests a fake clock), so no wall-clock read
// hides in here and every timeout is tested.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "lockstep_barrier.hpp"

namespace navbench::simnode {

struct WaitClock {
  using TimePoint = std::chrono::steady_clock::time_point;
  std::function<TimePoint()> now;
  /// Handles bus messages for at most `timeout_ms` (it may return as soon as one arrived).
  std::function<void(int timeout_ms)> pump;
  /// A stop was asked for (a signal, SIM_CONTROL stop).
  std::function<bool()> stopped;
};

/// Waits until every participant has sent READY, calling `announce` (the simulator's own
/// READY) at once and then every 200 ms, because a participant that starts later missed
/// the earlier ones. Returns why it gave up: a stop, or `timeout` passed (naming who is
/// missing); nullopt when all are ready.
std::optional<std::string> waitForReady(const LockstepBarrier& barrier, const WaitClock& clock,
                                        std::chrono::milliseconds timeout,
                                        const std::function<void()>& announce);

/// Waits until every participant has synced `frame`. Returns the failure when `deadline`
/// passes first, naming the late ones; nullopt when all synced or a stop was asked for
/// (the run then ends normally).
std::optional<std::string> waitForSyncs(const LockstepBarrier& barrier, std::int64_t frame,
                                        const WaitClock& clock, std::chrono::milliseconds deadline);

/// Handles bus messages until `until` (real-time mode's frame pacing).
void pumpUntil(const WaitClock& clock, WaitClock::TimePoint until);

}  // namespace navbench::simnode
