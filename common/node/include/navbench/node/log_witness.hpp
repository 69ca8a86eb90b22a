#pragma once
// Flow control against the real lcm-logger. The logger is no lockstep participant and
// its subscription queues 30 messages, dropping the newest beyond that, so a simulator
// running at hundreds of times real time would outrun it on a busy machine. Run with
// --flush-interval=1, the logger's file grows as it writes; the simulator counts every
// message it sees on the bus and, before each frame, waits until the file holds all but
// the last `max_lag_messages` of them, less `slack_bytes`: messages in flight when
// counting starts may or may not be in the file's base. This is flow control; whether
// the log is complete is checked on the log itself afterwards (frames contiguous).
//
// The logger flushes only while writing an event that arrived more than the flush
// interval after its last flush, so the tail of a burst can sit in its stdio buffer until
// the next message; and a logger that dropped messages never writes their bytes. A wait
// that makes no progress therefore nudges: the caller publishes one message carrying a
// token, and the wait ends when the token is in the file. On loopback a message the
// simulator has seen is already queued at the logger's socket, and the logger writes in
// arrival order, so everything the simulator saw before the nudge is then written or lost
// for good; the bytes still missing are counted as lost and the accounting starts again
// from the file. A file that does not grow for much longer means the logger is hung or
// gone.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace navbench::node {

class LogWitness {
 public:
  LogWitness(std::string log_path, int max_lag_messages, std::int64_t slack_bytes = 2048);

  // Starts counting: the log's current size and the messages seen so far are the base.
  void start();
  // A message of this channel name and payload length was seen on the bus.
  void observed(std::size_t channel_length, std::size_t payload_length);
  struct WaitOutcome {
    bool caught_up = true;  // false: the file did not grow for `stall_after`
    int nudges = 0;
    std::int64_t lost_bytes = 0;  // seen on the bus, never written by the logger
  };
  // Publishes one message whose payload contains `token`.
  using Nudge = std::function<void(const std::string& token)>;
  // Waits until the log holds every observed message but the last max_lag_messages, or
  // until a nudge is in the file. Nudges each time the file has not grown for
  // `nudge_after` (since the wait began, the last growth or the last nudge); gives up once
  // it has not grown for `stall_after`.
  WaitOutcome waitCaughtUp(std::chrono::microseconds nudge_after,
                           std::chrono::milliseconds stall_after, const Nudge& nudge);
  // Bytes the log is short of the target (for the error message).
  std::int64_t shortfallBytes() const;
  std::int64_t messagesObserved() const { return static_cast<std::int64_t>(cumulative_.size()); }
  // Bytes seen on the bus that the logger never wrote, over every wait so far.
  std::int64_t lostBytes() const { return lost_bytes_; }

  // Size of one event in an LCM log: sync word, event number, timestamp, channel length,
  // payload length, then the channel and the payload.
  static std::int64_t eventBytes(std::size_t channel_length, std::size_t payload_length);

 private:
  std::int64_t fileSize() const;
  std::int64_t targetBytes() const;
  // Offset of `token` in the file at or after `from`, or -1; `from` moves on, keeping an
  // overlap so a token across two reads is found.
  std::int64_t findInFile(const std::string& token, std::int64_t& from) const;

  std::string path_;
  int max_lag_;
  std::int64_t slack_bytes_;
  bool started_ = false;
  std::int64_t base_file_ = 0;
  std::int64_t running_total_ = 0;
  std::int64_t lost_bytes_ = 0;
  std::int64_t waits_ = 0;  // numbers each wait's token
  // running total after each observed message since start()
  std::vector<std::int64_t> cumulative_;
};

}  // namespace navbench::node
