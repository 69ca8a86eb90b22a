#include "navbench/node/log_witness.hpp"

#include <sys/stat.h>

#include <thread>

namespace navbench::node {

LogWitness::LogWitness(std::string log_path, int max_lag_messages, std::int64_t slack_bytes)
    : path_(std::move(log_path)), max_lag_(max_lag_messages), slack_bytes_(slack_bytes) {}

std::int64_t LogWitness::eventBytes(std::size_t channel_length, std::size_t payload_length) {
  return 4 + 8 + 8 + 4 + 4 + static_cast<std::int64_t>(channel_length + payload_length);
}

std::int64_t LogWitness::fileSize() const {
  struct stat info {};
  if (stat(path_.c_str(), &info) != 0) return 0;
  return static_cast<std::int64_t>(info.st_size);
}

void LogWitness::start() {
  started_ = true;
  base_file_ = fileSize();
  running_total_ = 0;
  cumulative_.clear();
}

void LogWitness::observed(std::size_t channel_length, std::size_t payload_length) {
  if (!started_) return;
  running_total_ += eventBytes(channel_length, payload_length);
  cumulative_.push_back(running_total_);
}

std::int64_t LogWitness::targetBytes() const {
  const auto count = static_cast<std::int64_t>(cumulative_.size());
  const std::int64_t index = count - max_lag_;
  return index <= 0 ? 0 : cumulative_[static_cast<std::size_t>(index - 1)];
}

std::int64_t LogWitness::shortfallBytes() const {
  return targetBytes() - (fileSize() - base_file_);
}

bool LogWitness::waitCaughtUp(std::chrono::milliseconds max_wait) {
  const auto deadline = std::chrono::steady_clock::now() + max_wait;
  while (shortfallBytes() > slack_bytes_) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  return true;
}

}  // namespace navbench::node
