#pragma once
// navbench-ssl-probe: talks to a running navbench-ssl-gateway from both sides, the LCM bus
// and the league's UDP protocols, to measure its added latency and CPU
// (docs/ssl_protocols.md, "Performance") and to check it end to end (test/bus_smoke.sh).

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "navbench/node/bus.hpp"
#include "navbench/ssl/udp.hpp"
#include "nbmsg/process_status_t.hpp"

namespace navbench::ssl::probe {

using Clock = std::chrono::steady_clock;

struct Options {
  std::string lcm_url;
  int frames = 600;
  double rate_hz = 60.0;
  std::string vision_address = "224.5.23.2";
  int vision_port = 10020;
  std::string referee_address = "224.5.23.1";
  int referee_port = 10003;
  std::string control_host = "127.0.0.1";
  int blue_port = 10301;
  int yellow_port = 10302;
  int simulator_port = 10300;
  bool check = false;
  std::string gateway_name = "ssl-gateway";
  std::string json;
};

/// Latencies of one path, us.
class Latencies {
 public:
  void add(Clock::duration d) {
    us_.push_back(std::chrono::duration<double, std::micro>(d).count());
  }
  std::size_t count() const { return us_.size(); }
  double quantile(double q) const;

 private:
  std::vector<double> us_;
};

/// A failed check: printed, counted, and the exit status is 1.
class Checks {
 public:
  void expect(bool ok, const std::string& what);
  int failures() const { return failures_; }

 private:
  int failures_ = 0;
};

/// The bus plus extra sockets, polled together.
class Loop {
 public:
  explicit Loop(const std::string& lcm_url);
  node::Bus& bus() { return bus_; }
  void watch(int fd, std::function<void()> on_readable);
  /// Polls until `done()` or `timeout`; false on timeout.
  bool until(const std::function<bool()>& done, std::chrono::milliseconds timeout);
  /// The gateway's pid, once its PROCESS_STATUS has been seen (0 before).
  int gatewayPid() const { return gateway_pid_; }
  const nbmsg::process_status_t& gatewayStatus() const { return gateway_status_; }
  void followGateway(const std::string& name);

 private:
  node::Bus bus_;
  std::vector<int> fds_;
  std::vector<std::function<void()>> handlers_;
  int gateway_pid_ = 0;
  nbmsg::process_status_t gateway_status_;
};

/// CPU time (user + system) the process has used so far, s; -1 when unreadable.
double processCpuSeconds(int pid);

struct Report {
  std::map<std::string, Latencies> latencies;
  double gateway_cpu_s = 0.0;
  double simulated_s = 0.0;
  void print(const std::string& json_path) const;
};

int runServeProbe(const Options& options);
int runClientProbe(const Options& options);

}  // namespace navbench::ssl::probe
