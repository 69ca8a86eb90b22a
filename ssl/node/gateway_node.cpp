#include "gateway_node.hpp"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "navbench/common/types.hpp"
#include "navbench/node/lockstep.hpp"
#include "nbmsg/process_status_t.hpp"

namespace navbench::ssl::gateway {

namespace {
constexpr const char* kVersion = "0.1.0";
// READY until the first input (LCM has no discovery), then a heartbeat now and then.
constexpr auto kReadyEvery = std::chrono::milliseconds(100);
constexpr auto kHeartbeatEvery = std::chrono::seconds(5);
}  // namespace

double Timings::quantileUs(double q) const {
  if (ns_.empty()) return 0.0;
  std::vector<std::int64_t> sorted = ns_;
  std::sort(sorted.begin(), sorted.end());
  const auto at = static_cast<std::size_t>(std::lround(q * static_cast<double>(sorted.size() - 1)));
  return static_cast<double>(sorted[at]) / 1000.0;
}

GatewayNode::GatewayNode(const Options& options, const std::string& mode)
    : options_(options), mode_(mode), bus_("navbench-ssl-gateway", options.lcm_url) {}

void GatewayNode::watch(int fd, std::function<void()> on_readable) {
  fds_.push_back(fd);
  handlers_.push_back(std::move(on_readable));
}

void GatewayNode::reject(const std::vector<Problem>& problems) {
  for (const Problem& p : problems) bus_.report().reject(p.kind, p.detail);
}

int GatewayNode::run() {
  const auto start = Clock::now();
  auto last_status = start - std::chrono::hours(1);
  std::vector<pollfd> polls;
  for (int fd : fds_) polls.push_back({fd, POLLIN, 0});
  while (!node::stopRequested() && stop_reason_.empty()) {
    const auto now = Clock::now();
    if (options_.duration_s > 0.0 &&
        now - start >= std::chrono::duration<double>(options_.duration_s)) {
      break;
    }
    if (now - last_status >=
        (started_ ? std::chrono::milliseconds(kHeartbeatEvery) : kReadyEvery)) {
      publishStatus(started_ ? nbmsg::process_status_t::STATE_HEARTBEAT
                             : nbmsg::process_status_t::STATE_READY,
                    mode_);
      last_status = now;
    }
    for (pollfd& p : polls) p.revents = 0;
    const int ready = poll(polls.data(), polls.size(), waitMs());
    if (ready < 0 && errno != EINTR) {
      std::cerr << "navbench-ssl-gateway: error: poll: " << std::strerror(errno) << std::endl;
      publishStatus(nbmsg::process_status_t::STATE_FAILED, "poll failed");
      return 1;
    }
    for (std::size_t i = 0; i < polls.size() && ready > 0; ++i) {
      if ((polls[i].revents & (POLLIN | POLLERR)) != 0) handlers_[i]();
    }
    tick(Clock::now());
  }
  if (stop_reason_.empty())
    stop_reason_ = node::stopRequested() ? "stop signal" : "duration reached";
  if (failed_) std::cerr << "navbench-ssl-gateway: error: " << stop_reason_ << std::endl;
  publishStatus(
      failed_ ? nbmsg::process_status_t::STATE_FAILED : nbmsg::process_status_t::STATE_STOPPING,
      stop_reason_);
  std::cerr << "navbench-ssl-gateway: " << mode_ << " done; " << timingText();
  const std::string rejected = bus_.report().summary();
  if (!rejected.empty()) std::cerr << rejected;
  writeSummary();
  return failed_ ? 3 : 0;
}

void GatewayNode::publishStatus(std::int8_t state, const std::string& detail) {
  auto status = node::makeStatus(options_.name, state, kVersion, options_.config_hash, detail,
                                 last_utime_, bus_.report());
  for (const auto& [name, value] : counters_) {
    status.counter_names.push_back(name);
    status.counter_values.push_back(value);
  }
  status.num_counters = static_cast<std::int16_t>(status.counter_names.size());
  bus_.publish(node::kChannelStatus, status);
}

std::string GatewayNode::timingText() const {
  std::string text;
  for (const auto& [what, t] : timings_) {
    char line[200];
    std::snprintf(line, sizeof line, "%s: %zu, processing median %.1f us, p99 %.1f us; ",
                  what.c_str(), t.count(), t.quantileUs(0.5), t.quantileUs(0.99));
    text += line;
  }
  return text + "\n";
}

void GatewayNode::writeSummary() {
  if (options_.summary_json.empty()) return;
  nlohmann::json out;
  out["mode"] = mode_;
  out["stopped"] = stop_reason_;
  // the last sim time seen or published (VISION utime), s: a run's length on this clock
  out["sim_time_s"] = utimeToSeconds(last_utime_);
  out["counters"] = counters_;
  out["rejected"] = bus_.report().counts();
  for (const auto& [what, t] : timings_) {
    out["processing_us"][what] = {
        {"count", t.count()}, {"median", t.quantileUs(0.5)}, {"p99", t.quantileUs(0.99)}};
  }
  std::ofstream(options_.summary_json) << out.dump(2) << "\n";
}

}  // namespace navbench::ssl::gateway
