#pragma once
// Counts rejected input by kind and prints the first rejection of each kind, with what
// was wrong and where. Nodes publish the counters in PROCESS_STATUS.

#include <cstdint>
#include <map>
#include <string>

namespace navbench::node {

class BadInputReport {
 public:
  explicit BadInputReport(std::string program) : program_(std::move(program)) {}

  // `kind` is a short stable key ("decode:COMMANDS_BLUE", "not_finite", ...);
  // `detail` says what and where. Prints once per kind to stderr.
  void reject(const std::string& kind, const std::string& detail);

  const std::map<std::string, std::int64_t>& counts() const { return counts_; }
  std::int64_t total() const;

  // One line per kind, for the end-of-run summary.
  std::string summary() const;

 private:
  std::string program_;
  std::map<std::string, std::int64_t> counts_;
};

}  // namespace navbench::node
