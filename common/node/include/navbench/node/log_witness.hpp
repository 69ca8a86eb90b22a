#pragma once
// Flow control against the real lcm-logger. The logger is no lockstep participant and
// its subscription queues 30 messages, dropping the newest beyond that, so a simulator
// running at hundreds of times real time would outrun it on a busy machine. Run with
// --flush-interval=1, the logger's file grows as it writes; the simulator counts every
// message it sees on the bus and, before each frame, waits until the file holds all but
// the last `max_lag_messages` of them, less `slack_bytes`: messages in flight when
// counting starts may or may not be in the file's base. This is flow control; whether
// the log is complete is checked on the log itself afterwards (frames contiguous).

#include <chrono>
#include <cstdint>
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
  // Waits until the log holds every observed message but the last max_lag_messages.
  // Returns false if `max_wait` passes first.
  bool waitCaughtUp(std::chrono::milliseconds max_wait);
  // Bytes the log is short of the target (for the error message).
  std::int64_t shortfallBytes() const;
  std::int64_t messagesObserved() const { return static_cast<std::int64_t>(cumulative_.size()); }

  // Size of one event in an LCM log: sync word, event number, timestamp, channel length,
  // payload length, then the channel and the payload.
  static std::int64_t eventBytes(std::size_t channel_length, std::size_t payload_length);

 private:
  std::int64_t fileSize() const;
  std::int64_t targetBytes() const;

  std::string path_;
  int max_lag_;
  std::int64_t slack_bytes_;
  bool started_ = false;
  std::int64_t base_file_ = 0;
  std::int64_t running_total_ = 0;
  // running total after each observed message since start()
  std::vector<std::int64_t> cumulative_;
};

}  // namespace navbench::node
