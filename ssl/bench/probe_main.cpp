// navbench-ssl-probe --serve | --client: drives a running navbench-ssl-gateway of that mode
// from both sides and prints its added latency (median, p99) per path and its CPU per
// simulated second; with --check it also fails on any wrong or missing answer.

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "navbench/node/args.hpp"
#include "navbench/node/lockstep.hpp"
#include "probe.hpp"

namespace navbench::ssl::probe {

double Latencies::quantile(double q) const {
  if (us_.empty()) return 0.0;
  std::vector<double> sorted = us_;
  std::sort(sorted.begin(), sorted.end());
  return sorted[static_cast<std::size_t>(std::lround(q * static_cast<double>(sorted.size() - 1)))];
}

void Checks::expect(bool ok, const std::string& what) {
  if (ok) return;
  ++failures_;
  std::cerr << "navbench-ssl-probe: CHECK FAILED: " << what << std::endl;
}

// One bus whatever the environment says: the probe stands in for both sides of it. The
// bus's socket exists once something subscribed, so until() asks for it each time.
Loop::Loop(const std::string& lcm_url) : bus_("navbench-ssl-probe", lcm_url, "") {}

void Loop::watch(int fd, std::function<void()> on_readable) {
  fds_.push_back(fd);
  handlers_.push_back(std::move(on_readable));
}

void Loop::followGateway(const std::string& name) {
  bus_.subscribe<nbmsg::process_status_t>(
      node::kChannelStatus, [this, name](const nbmsg::process_status_t& msg, const std::string&) {
        if (msg.participant != name) return;
        gateway_pid_ = msg.pid;
        gateway_status_ = msg;
      });
}

bool Loop::until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  std::vector<pollfd> polls;
  for (int fd : fds_) polls.push_back({fd, POLLIN, 0});
  const std::vector<int> bus_fds = bus_.fileDescriptors();
  for (int fd : bus_fds) polls.push_back({fd, POLLIN, 0});
  while (!done()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
    if (left.count() <= 0) return false;
    for (pollfd& p : polls) p.revents = 0;
    if (poll(polls.data(), polls.size(), static_cast<int>(left.count()) + 1) < 0 &&
        errno != EINTR) {
      return false;
    }
    bool bus_ready = false;
    for (std::size_t i = 0; i < polls.size(); ++i) {
      if ((polls[i].revents & POLLIN) == 0) continue;
      if (i < handlers_.size()) {
        handlers_[i]();
      } else {
        bus_ready = true;
      }
    }
    if (bus_ready) bus_.handleFor(0);
  }
  return true;
}

double processCpuSeconds(int pid) {
  // schedstat's first field is the time on a CPU in ns, summed over the threads; /proc/PID/stat
  // counts in clock ticks (10 ms), too coarse for a process that works 50 us per frame.
  std::ifstream in("/proc/" + std::to_string(pid) + "/schedstat");
  double ns = -1.0;
  if (!(in >> ns)) return -1.0;
  return ns * 1e-9;
}

void Report::print(const std::string& json_path) const {
  nlohmann::json out;
  for (const auto& [path, l] : latencies) {
    std::printf("%-34s n=%5zu  median %8.1f us  p99 %8.1f us\n", path.c_str(), l.count(),
                l.quantile(0.5), l.quantile(0.99));
    out["latency_us"][path] = {
        {"count", l.count()}, {"median", l.quantile(0.5)}, {"p99", l.quantile(0.99)}};
  }
  if (simulated_s > 0.0) {
    std::printf("gateway CPU %.3f s over %.1f s simulated: %.2f ms per simulated second\n",
                gateway_cpu_s, simulated_s, 1000.0 * gateway_cpu_s / simulated_s);
    out["gateway_cpu_s"] = gateway_cpu_s;
    out["simulated_s"] = simulated_s;
    out["cpu_ms_per_simulated_s"] = 1000.0 * gateway_cpu_s / simulated_s;
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
}

}  // namespace navbench::ssl::probe

int main(int argc, char** argv) {
  namespace probe = navbench::ssl::probe;
  navbench::node::Args args("navbench-ssl-probe",
                            "Measures (and with --check, checks) a running navbench-ssl-gateway.");
  args.flag("serve", "probe a gateway in --serve mode");
  args.flag("client", "probe a gateway in --client mode");
  args.flag("check", "fail (exit 1) on a wrong or missing answer; also sends hostile input");
  args.option("lcm-url", "", "LCM URL of the gateway's bus");
  args.option("frames", "600", "vision frames to send");
  args.option("rate-hz", "60", "vision frames per second");
  args.option("vision-port", "10020", "the gateway's vision port");
  args.option("gateway-name", "ssl-gateway", "the gateway's participant name");
  args.option("json", "", "write the numbers to this file");
  try {
    if (!args.parse(argc, argv)) return 0;
    probe::Options options;
    options.lcm_url = args.str("lcm-url");
    options.frames = static_cast<int>(args.integer("frames"));
    options.rate_hz = args.num("rate-hz");
    options.vision_port = static_cast<int>(args.integer("vision-port"));
    options.check = args.on("check");
    options.gateway_name = args.str("gateway-name");
    options.json = args.str("json");
    if (args.on("serve") == args.on("client")) {
      throw std::invalid_argument("give exactly one of --serve and --client");
    }
    return args.on("serve") ? probe::runServeProbe(options) : probe::runClientProbe(options);
  } catch (const std::exception& error) {
    std::cerr << "navbench-ssl-probe: error: " << error.what() << std::endl;
    return 1;
  }
}
