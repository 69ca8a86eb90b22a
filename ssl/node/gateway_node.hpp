#pragma once
// What both modes of navbench-ssl-gateway share: the bus, the rejection report, the
// PROCESS_STATUS announcements with the gateway's counters, a poll over the sockets, and
// the per-message processing times the benchmark reads (docs/ssl_protocols.md,
// "Performance").

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "navbench/node/bus.hpp"
#include "navbench/ssl/config.hpp"
#include "navbench/ssl/types.hpp"

namespace navbench::ssl::gateway {

using Clock = std::chrono::steady_clock;

struct Options {
  std::string name = "ssl-gateway";
  std::string lcm_url;
  double duration_s = 0.0;  // 0: until a stop signal
  std::string summary_json;
  std::string config_hash;
  GatewayConfig config;
};

/// Processing times of one kind of message, ns (wall clock, this process only).
class Timings {
 public:
  void add(Clock::duration d) {
    ns_.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
  }
  std::size_t count() const { return ns_.size(); }
  /// q in [0, 1]; 0 for no samples.
  double quantileUs(double q) const;

 private:
  std::vector<std::int64_t> ns_;
};

class GatewayNode {
 public:
  GatewayNode(const Options& options, const std::string& mode);
  virtual ~GatewayNode() = default;

  /// Runs until a stop signal or --duration-s; returns the exit code.
  int run();

 protected:
  /// Registers the sockets to wait on (with their handlers) before run().
  void watch(int fd, std::function<void()> on_readable);
  /// Called after every wake-up (timers); `now` is the wall clock of the wake-up.
  virtual void tick(Clock::time_point now) = 0;
  /// The longest poll wait the mode allows now, ms.
  virtual int waitMs() const { return 100; }

  void reject(const std::vector<Problem>& problems);
  void count(const std::string& name, std::int64_t by = 1) { counters_[name] += by; }
  void started(std::int64_t utime) {
    started_ = true;
    last_utime_ = utime;
  }
  /// Ends run() after the current wake-up, with STOPPING saying `why` (--client: the run's
  /// coach asked its simulator to stop, and the gateway is that simulator's end).
  void requestStop(const std::string& why) { stop_reason_ = why; }
  /// Ends run() with FAILED and exit status 3, after one error line saying `why`.
  void fail(const std::string& why) {
    stop_reason_ = why;
    failed_ = true;
  }
  Timings& timings(const std::string& what) { return timings_[what]; }

  node::Bus& bus() { return bus_; }
  const Options& options() const { return options_; }

 private:
  void publishStatus(std::int8_t state, const std::string& detail);
  void writeSummary();
  std::string timingText() const;

  Options options_;
  std::string mode_;
  node::Bus bus_;
  std::vector<int> fds_;
  std::vector<std::function<void()>> handlers_;
  std::map<std::string, std::int64_t> counters_;
  std::map<std::string, Timings> timings_;
  bool started_ = false;
  std::int64_t last_utime_ = 0;
  std::string stop_reason_;
  bool failed_ = false;
};

}  // namespace navbench::ssl::gateway
