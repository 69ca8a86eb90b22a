#include "lockstep_wait.hpp"

#include <algorithm>

namespace navbench::simnode {

namespace {

using std::chrono::duration_cast;
using std::chrono::milliseconds;

constexpr milliseconds kAnnouncePeriod{200};
constexpr int kReadyPumpMs = 20;
constexpr long long kSyncPumpMaxMs = 100;

}  // namespace

std::optional<std::string> waitForReady(const LockstepBarrier& barrier, const WaitClock& clock,
                                        milliseconds timeout,
                                        const std::function<void()>& announce) {
  const auto start = clock.now();
  auto last_announce = start - std::chrono::seconds(1);
  while (!barrier.allReady()) {
    if (clock.stopped()) return std::string("stop signal before all participants were ready");
    const auto now = clock.now();
    if (now - start > timeout) {
      return "participants not ready after " + std::to_string(timeout.count()) +
             " ms: " + joinNames(barrier.notReady());
    }
    if (now - last_announce > kAnnouncePeriod) {
      announce();
      last_announce = now;
    }
    clock.pump(kReadyPumpMs);
  }
  return std::nullopt;
}

std::optional<std::string> waitForSyncs(const LockstepBarrier& barrier, std::int64_t frame,
                                        const WaitClock& clock, milliseconds deadline) {
  const auto start = clock.now();
  while (true) {
    if (barrier.allSynced(frame) || clock.stopped()) return std::nullopt;
    const auto waited = clock.now() - start;
    if (waited > deadline) {
      return "participant(s) " + joinNames(barrier.lateFor(frame)) + " missed the " +
             std::to_string(deadline.count()) + " ms deadline for frame " + std::to_string(frame);
    }
    const long long left_ms = duration_cast<milliseconds>(deadline - waited).count();
    clock.pump(static_cast<int>(std::max<long long>(1, std::min(left_ms, kSyncPumpMaxMs))));
  }
}

void pumpUntil(const WaitClock& clock, WaitClock::TimePoint until) {
  while (true) {
    const long long left_ms = duration_cast<milliseconds>(until - clock.now()).count();
    if (left_ms <= 0) return;
    clock.pump(static_cast<int>(left_ms));
  }
}

}  // namespace navbench::simnode
