// navbench-record: records every message on an LCM bus into a standard LCM log (read by
// lcm-logplayer, lcm-spy and navbench's analysis unchanged), and says exactly what it
// could not record, sender by sender (docs/recording.md).
//
// It reads the bus's multicast datagrams itself (recorder/lcm_wire.hpp) instead of through
// an LCM subscription: its own socket has a large buffer and no queue that drops, and the
// datagrams tell who sent them and with which sequence number. With --lockstep NAME it is
// a lockstep participant (docs/lockstep.md): it sends SYNC(k) once SIM_TRUTH(k) is
// written, so the simulator never runs more than a frame ahead of the record. On a split
// bus (--uplink-url, docs/lockstep.md "The uplink") it reads both URLs into one log.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "navbench/node/args.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/multicast_socket.hpp"
#include "navbench/node/param_options.hpp"
#include "navbench/node/validate.hpp"
#include "navbench/recorder/lcm_wire.hpp"
#include "nbmsg/process_status_t.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/sync_t.hpp"

namespace node = navbench::node;
namespace rec = navbench::recorder;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kProgram = "navbench-record";
constexpr const char* kVersion = "0.1.0";

std::int64_t wallMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// One socket the recorder reads: the bus, or its uplink.
struct Source {
  Source(const rec::UdpmAddress& address, long long recv_buf_bytes, bool is_uplink)
      : socket(address, recv_buf_bytes), uplink(is_uplink) {}
  node::MulticastSocket socket;
  bool uplink;
};

struct Options {
  std::string out;
  std::string uplink_url;  // empty: the bus is not split
  std::string lockstep;    // participant name; empty: a plain recorder
  std::string simulator = node::kSimulatorName;
  rec::RecorderConfig config;
  std::string summary_json;
  bool quiet = false;
};

class Recorder {
 public:
  // Both sockets are joined before the log exists: the runner starts the other processes
  // once it sees the log, and a message sent before a socket joined would be lost.
  Recorder(const Options& options, const std::string& url)
      : options_(options),
        bus_source_(rec::parseUdpmUrl(url), bufferBytes(url, options.config), false),
        uplink_source_(
            options.uplink_url.empty()
                ? nullptr
                : std::make_unique<Source>(rec::parseUdpmUrl(options.uplink_url),
                                           bufferBytes(options.uplink_url, options.config), true)),
        log_(openLog(options.out)),
        bus_(options.lockstep.empty()
                 ? nullptr
                 : std::make_unique<node::Bus>(kProgram, url, options.uplink_url)) {}

  int run() {
    auto last_ready = Clock::now() - std::chrono::seconds(1);
    while (!node::stopRequested()) {
      if (bus_ && !started_ && Clock::now() - last_ready >= std::chrono::milliseconds(100)) {
        publishStatus(nbmsg::process_status_t::STATE_READY, "recording");
        last_ready = Clock::now();
      }
      const int ready = waitForData(20);
      if (ready < 0 && errno != EINTR) return finish(1, std::string("poll: ") + strerror(errno));
      if (ready > 0 && !receiveEverything()) return finish(1, write_error_);
      if (Clock::now() - last_flush_ >= flush_every_ && !flush()) {
        return finish(1, write_error_);
      }
    }
    // Every process of the run ended before the runner stopped us: what they sent is in
    // the socket already. Take it, then say goodbye and record that too.
    if (!receiveEverything()) return finish(1, write_error_);
    if (bus_) {
      publishStatus(nbmsg::process_status_t::STATE_STOPPING, "stopped");
      const auto until = Clock::now() + std::chrono::milliseconds(500);
      while (!own_final_seen_ && Clock::now() < until) {
        if (waitForData(10) > 0 && !receiveEverything()) return finish(1, write_error_);
      }
      // Our status's uplink copy went out before the bus's copy we have just seen.
      if (uplink_source_ && !receiveAll(*uplink_source_)) return finish(1, write_error_);
    }
    return finish(flush() ? 0 : 1, write_error_);
  }

 private:
  static long long bufferBytes(const std::string& url, const rec::RecorderConfig& config) {
    const long long from_url = rec::parseUdpmUrl(url).recv_buf_bytes;
    return std::max<long long>(from_url,
                               static_cast<long long>(config.socket_buffer_mb * 1048576.0));
  }

  static std::unique_ptr<lcm::LogFile> openLog(const std::string& path) {
    auto log = std::make_unique<lcm::LogFile>(path, "w");
    if (!log->good()) {
      throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
    }
    return log;
  }

  // Waits up to timeout_ms for a datagram on the bus or the uplink: poll()'s result.
  int waitForData(int timeout_ms) {
    pollfd wait[2] = {{bus_source_.socket.fd(), POLLIN, 0}, {-1, POLLIN, 0}};
    if (uplink_source_) wait[1].fd = uplink_source_->socket.fd();
    return poll(wait, uplink_source_ ? 2 : 1, timeout_ms);
  }

  // The uplink first: what a participant sent there for a frame is older than the
  // simulator's next frame on the bus.
  bool receiveEverything() {
    return (!uplink_source_ || receiveAll(*uplink_source_)) && receiveAll(bus_source_);
  }

  // Reads every datagram the source's socket holds. False on a write error.
  bool receiveAll(Source& source) {
    return source.socket.readAll([&](const node::Datagram& datagram) {
      auto message = assembler_.feed(datagram.sender, datagram.data, datagram.size);
      const std::int64_t utime = datagram.kernel_utime != 0 ? datagram.kernel_utime : wallMicros();
      return !message || record(*message, utime, source.uplink);
    });
  }

  std::int64_t kernelDrops() const {
    return bus_source_.socket.kernelDrops() +
           (uplink_source_ ? uplink_source_->socket.kernelDrops() : 0);
  }

  bool record(const rec::WireMessage& message, std::int64_t utime, bool from_uplink) {
    if (from_uplink && message.channel == node::kChannelStatus) {
      // The uplink's copy of a status (node::Bus sends one there): it says whose the
      // uplink sender is and when it ended. The log keeps the bus's copy only.
      onStatus(ledger_.delivered(message), message);
      ++status_copies_;
      return true;
    }
    const bool frame_tick = !from_uplink && message.channel == node::kChannelTruth;
    // Frame k-1's uplink messages (commands, SYNCs) were in the uplink socket before the
    // simulator sent SIM_TRUTH(k): they go into the log first, as on a single bus.
    if (frame_tick && uplink_source_ && !receiveAll(*uplink_source_)) return false;
    // Two sockets' receive times interleave: the log's stay in order (lcm-logplayer
    // waits on their differences).
    utime = std::max(utime, last_timestamp_);
    last_timestamp_ = utime;
    lcm::LogEvent event{};
    event.timestamp = utime;
    event.channel = message.channel;
    event.datalen = static_cast<std::int32_t>(message.payload.size());
    event.data = const_cast<std::uint8_t*>(message.payload.data());
    if (log_->writeEvent(&event) != 0) {
      write_error_ = "cannot write " + options_.out + ": " + std::strerror(errno);
      return false;
    }
    rec::SenderRecord& sender = ledger_.delivered(message);
    if (message.channel == node::kChannelStatus) onStatus(sender, message);
    if (bus_ && frame_tick) onTruth(sender, message);
    return true;
  }

  void onStatus(rec::SenderRecord& sender, const rec::WireMessage& message) {
    nbmsg::process_status_t status;
    if (!node::decodeMessage(status, message.payload.data(), message.payload.size())) return;
    sender.participant = status.participant;
    sender.pid = status.pid;
    if (status.state == nbmsg::process_status_t::STATE_STOPPING ||
        status.state == nbmsg::process_status_t::STATE_FAILED) {
      sender.final_status = true;
      if (bus_ && status.participant == options_.lockstep && status.pid == getpid()) {
        own_final_seen_ = true;
      }
    }
  }

  // SIM_TRUTH(k) is written: SYNC(k). Only the simulator's frames count (the sender that
  // announced itself as the simulator), so a forged frame cannot move the lockstep.
  void onTruth(const rec::SenderRecord& sender, const rec::WireMessage& message) {
    if (sender.participant != options_.simulator) return;
    nbmsg::sim_truth_t truth;
    if (!node::decodeMessage(truth, message.payload.data(), message.payload.size())) return;
    if (node::checkTruth(truth)) return;
    started_ = true;
    last_utime_ = truth.utime;
    nbmsg::sync_t sync;
    sync.utime = truth.utime;
    sync.frame_number = truth.frame_number;
    sync.participant = options_.lockstep;
    bus_->publish(node::kChannelSync, sync);
  }

  void publishStatus(std::int8_t state, const std::string& detail) {
    auto status = node::makeStatus(options_.lockstep, state, kVersion, "", detail, last_utime_,
                                   bus_->report());
    const std::pair<const char*, std::int64_t> counters[] = {
        {"recorded", ledger_.messages() - status_copies_},
        {"lost", ledger_.lost()},
        {"kernel_drops", kernelDrops()},
        {"malformed_datagrams", assembler_.malformed()}};
    for (const auto& [name, value] : counters) {
      status.counter_names.emplace_back(name);
      status.counter_values.push_back(value);
    }
    status.num_counters = static_cast<std::int16_t>(status.counter_names.size());
    bus_->publish(node::kChannelStatus, status);
  }

  bool flush() {
    last_flush_ = Clock::now();
    if (std::fflush(log_->getFilePtr()) != 0) {
      write_error_ = "cannot write " + options_.out + ": " + std::strerror(errno);
      return false;
    }
    return true;
  }

  nlohmann::json summary() const {
    nlohmann::json senders = nlohmann::json::array();
    for (const auto& [address, s] : ledger_.senders()) {
      senders.push_back({{"address", address.str()},
                         {"participant", s.participant},
                         {"pid", s.pid},
                         {"first_seqno", s.first_seqno},
                         {"last_seqno", s.last_seqno},
                         {"messages", s.messages},
                         {"bytes", s.bytes},
                         {"lost", s.lost},
                         {"out_of_order", s.out_of_order},
                         {"final_status", s.final_status},
                         {"channels", s.channels}});
    }
    return {{"log", options_.out},
            {"messages", ledger_.messages() - status_copies_},
            {"uplink_status_copies", status_copies_},
            {"lost", ledger_.lost()},
            {"kernel_drops", kernelDrops()},
            {"malformed_datagrams", assembler_.malformed()},
            {"abandoned_long_messages", assembler_.abandoned()},
            {"socket_buffer_bytes", bus_source_.socket.bufferBytes()},
            {"senders", senders}};
  }

  int finish(int code, const std::string& error) {
    log_.reset();  // closes the file
    if (!error.empty()) std::cerr << kProgram << ": error: " << error << std::endl;
    if (!options_.summary_json.empty()) {
      std::ofstream(options_.summary_json) << summary().dump(2) << "\n";
    }
    if (!options_.quiet || ledger_.lost() > 0 || kernelDrops() > 0) {
      std::cerr << kProgram << ": " << ledger_.messages() - status_copies_ << " messages from "
                << ledger_.senders().size() << " senders into " << options_.out << "; lost "
                << ledger_.lost() << ", kernel drops " << kernelDrops() << ", malformed datagrams "
                << assembler_.malformed() << std::endl;
    }
    return code;
  }

  Options options_;
  Source bus_source_;
  std::unique_ptr<Source> uplink_source_;  // null: the bus is not split
  std::unique_ptr<lcm::LogFile> log_;
  std::unique_ptr<node::Bus> bus_;
  rec::Reassembler assembler_;
  rec::SenderLedger ledger_;
  std::int64_t status_copies_ = 0;
  std::int64_t last_timestamp_ = 0;
  bool started_ = false;
  bool own_final_seen_ = false;
  std::int64_t last_utime_ = 0;
  std::chrono::microseconds flush_every_{static_cast<long long>(options_.config.flush_ms * 1000.0)};
  Clock::time_point last_flush_ = Clock::now();
  std::string write_error_;
};

}  // namespace

int main(int argc, char** argv) {
  node::Args args(kProgram,
                  "Records every message on the LCM bus into a standard LCM log file and\n"
                  "accounts for each sender's messages by their sequence numbers.");
  args.option("out", "", "the LCM log file to write (required)");
  args.flag("force", "overwrite --out if it exists");
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("uplink-url", "",
              std::string("the uplink's LCM URL on a split bus (default: ") +
                  node::kUplinkUrlVariable + ", unset: one bus)");
  args.option("lockstep", "",
              "take part in the simulator's lockstep under this participant name: SYNC(k) "
              "once SIM_TRUTH(k) is written");
  args.option("simulator", node::kSimulatorName, "the simulator's participant name");
  args.option("summary-json", "", "write what was recorded and lost, by sender, to this file");
  args.flag("quiet", "print the closing summary only when something was lost");
  node::declareParamOptions(args, "recorder");
  try {
    if (!args.parse(argc, argv)) return 0;
    Options options;
    navbench::params::read(options.config, node::paramTree(args));
    if (node::printDefaultsRequested(args)) {
      std::cout << navbench::params::defaultsYaml(options.config);
      return 0;
    }
    options.out = args.str("out");
    if (options.out.empty()) throw std::invalid_argument("--out LOG is required");
    if (!args.on("force") && std::ifstream(options.out).good()) {
      throw std::invalid_argument(options.out + " exists; pass --force to overwrite it");
    }
    options.lockstep = args.str("lockstep");
    options.simulator = args.str("simulator");
    options.summary_json = args.str("summary-json");
    options.quiet = args.on("quiet");
    options.uplink_url = args.str("uplink-url");
    if (options.uplink_url.empty()) options.uplink_url = node::uplinkUrlFromEnvironment();
    const std::string url = node::resolvedBusUrl(args.str("lcm-url"));
    node::installStopSignals();
    Recorder recorder(options, url);
    return recorder.run();
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
