#include "navbench/node/log_witness.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <iterator>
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

std::int64_t LogWitness::findInFile(const std::string& token, std::int64_t& from) const {
  std::ifstream file(path_, std::ios::binary);
  if (!file) return -1;
  file.seekg(from);
  const std::string chunk((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto at = chunk.find(token);
  if (at != std::string::npos) return from + static_cast<std::int64_t>(at);
  const auto keep = static_cast<std::int64_t>(token.size()) - 1;
  from += std::max<std::int64_t>(0, static_cast<std::int64_t>(chunk.size()) - keep);
  return -1;
}

LogWitness::WaitOutcome LogWitness::waitCaughtUp(std::chrono::microseconds nudge_after,
                                                 std::chrono::milliseconds stall_after,
                                                 const Nudge& nudge) {
  using Clock = std::chrono::steady_clock;
  WaitOutcome outcome;
  std::int64_t size = fileSize();
  auto last_growth = Clock::now();
  auto last_nudge = last_growth;
  // the nudge is written after every byte the file held when it was sent
  std::int64_t search_from = -1;
  const std::string token = "log-witness wait " + std::to_string(++waits_) + ";";
  while (targetBytes() - (size - base_file_) > slack_bytes_) {
    std::this_thread::sleep_for(std::chrono::microseconds(100));
    const auto now = Clock::now();
    const std::int64_t grown = fileSize();
    if (grown != size) {
      size = grown;
      last_growth = now;
      const std::int64_t token_at = search_from >= 0 ? findInFile(token, search_from) : -1;
      if (token_at >= 0) {
        // Everything seen before the nudge is written or lost: what the file lacks before
        // the nudge (to within the nudge's own header) is lost; account from the file.
        outcome.lost_bytes = std::max<std::int64_t>(0, running_total_ - (token_at - base_file_));
        lost_bytes_ += outcome.lost_bytes;
        base_file_ -= outcome.lost_bytes;
        return outcome;
      }
      continue;
    }
    if (now - last_growth > stall_after) {
      outcome.caught_up = false;
      return outcome;
    }
    if (now - std::max(last_growth, last_nudge) > nudge_after) {
      if (search_from < 0) search_from = size;
      nudge(token);
      ++outcome.nudges;
      last_nudge = now;
    }
  }
  return outcome;
}

}  // namespace navbench::node
