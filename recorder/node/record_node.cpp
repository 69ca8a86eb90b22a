// navbench-record: records every message on an LCM bus into a standard LCM log (read by
// lcm-logplayer, lcm-spy and navbench's analysis unchanged), and says exactly what it
// could not record, sender by sender (docs/recording.md).
//
// It reads the bus's multicast datagrams itself (recorder/lcm_wire.hpp) instead of through
// an LCM subscription: its own socket has a large buffer and no queue that drops, and the
// datagrams tell who sent them and with which sequence number. With --lockstep NAME it is
// a lockstep participant (docs/lockstep.md): it sends SYNC(k) once SIM_TRUTH(k) is
// written, so the simulator never runs more than a frame ahead of the record.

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
constexpr std::size_t kBatch = 64;
constexpr std::size_t kDatagramBytes = 65536;

std::int64_t wallMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The bus's multicast group joined on a socket of our own, with a kernel drop counter.
class BusSocket {
 public:
  BusSocket(const rec::UdpmAddress& address, long long recv_buf_bytes) {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) fail("socket");
    const int on = 1;
    // LCM's own receivers bind the same group and port with SO_REUSEADDR.
    if (setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) < 0) fail("SO_REUSEADDR");
    setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
    setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
    const int want = static_cast<int>(recv_buf_bytes);
    // Root (also in a user namespace of its own) may exceed net.core.rmem_max.
    if (setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &want, sizeof want) < 0) {
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &want, sizeof want);
    }
    socklen_t size = sizeof buffer_bytes_;
    getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer_bytes_, &size);
    sockaddr_in bind_to{};
    bind_to.sin_family = AF_INET;
    bind_to.sin_port = htons(static_cast<std::uint16_t>(address.port));
    if (inet_pton(AF_INET, address.group.c_str(), &bind_to.sin_addr) != 1) {
      throw std::invalid_argument("'" + address.group + "' is no IPv4 multicast address");
    }
    if (bind(fd_, reinterpret_cast<sockaddr*>(&bind_to), sizeof bind_to) < 0) fail("bind");
    ip_mreq join{};
    join.imr_multiaddr = bind_to.sin_addr;
    join.imr_interface.s_addr = htonl(INADDR_ANY);
    if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) < 0) {
      fail("joining " + address.group);
    }
  }
  ~BusSocket() { close(fd_); }
  BusSocket(const BusSocket&) = delete;
  BusSocket& operator=(const BusSocket&) = delete;

  int fd() const { return fd_; }
  int bufferBytes() const { return buffer_bytes_; }

 private:
  [[noreturn]] static void fail(const std::string& what) {
    throw std::runtime_error(what + ": " + std::strerror(errno));
  }
  int fd_ = -1;
  int buffer_bytes_ = 0;
};

struct Options {
  std::string out;
  std::string lockstep;  // participant name; empty: a plain recorder
  std::string simulator = node::kSimulatorName;
  rec::RecorderConfig config;
  std::string summary_json;
  bool quiet = false;
};

class Recorder {
 public:
  Recorder(const Options& options, const std::string& url)
      : options_(options),
        socket_(rec::parseUdpmUrl(url), bufferBytes(url, options.config)),
        log_(openLog(options.out)),
        bus_(options.lockstep.empty() ? nullptr : std::make_unique<node::Bus>(kProgram, url)),
        buffers_(kBatch * kDatagramBytes),
        controls_(kBatch * kControlBytes) {}

  int run() {
    auto last_ready = Clock::now() - std::chrono::seconds(1);
    while (!node::stopRequested()) {
      if (bus_ && !started_ && Clock::now() - last_ready >= std::chrono::milliseconds(100)) {
        publishStatus(nbmsg::process_status_t::STATE_READY, "recording");
        last_ready = Clock::now();
      }
      pollfd wait{socket_.fd(), POLLIN, 0};
      const int ready = poll(&wait, 1, 20);
      if (ready < 0 && errno != EINTR) return finish(1, std::string("poll: ") + strerror(errno));
      if (ready > 0 && !receiveAll()) return finish(1, write_error_);
      if (Clock::now() - last_flush_ >= flush_every_ && !flush()) {
        return finish(1, write_error_);
      }
    }
    // Every process of the run ended before the runner stopped us: what they sent is in
    // the socket already. Take it, then say goodbye and record that too.
    if (!receiveAll()) return finish(1, write_error_);
    if (bus_) {
      publishStatus(nbmsg::process_status_t::STATE_STOPPING, "stopped");
      const auto until = Clock::now() + std::chrono::milliseconds(500);
      while (!own_final_seen_ && Clock::now() < until) {
        pollfd wait{socket_.fd(), POLLIN, 0};
        if (poll(&wait, 1, 10) > 0 && !receiveAll()) return finish(1, write_error_);
      }
    }
    return finish(flush() ? 0 : 1, write_error_);
  }

 private:
  static constexpr std::size_t kControlBytes = 128;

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

  // Reads every datagram the socket holds. False on a write error.
  bool receiveAll() {
    while (true) {
      std::vector<mmsghdr> headers(kBatch);
      std::vector<iovec> vectors(kBatch);
      std::vector<sockaddr_in> from(kBatch);
      for (std::size_t i = 0; i < kBatch; ++i) {
        vectors[i] = {buffers_.data() + i * kDatagramBytes, kDatagramBytes};
        headers[i].msg_hdr.msg_name = &from[i];
        headers[i].msg_hdr.msg_namelen = sizeof(sockaddr_in);
        headers[i].msg_hdr.msg_iov = &vectors[i];
        headers[i].msg_hdr.msg_iovlen = 1;
        headers[i].msg_hdr.msg_control = controls_.data() + i * kControlBytes;
        headers[i].msg_hdr.msg_controllen = kControlBytes;
      }
      const int count = recvmmsg(socket_.fd(), headers.data(), kBatch, MSG_DONTWAIT, nullptr);
      if (count <= 0) return true;  // EAGAIN: the socket is empty (or EINTR)
      for (int i = 0; i < count; ++i) {
        const rec::SenderAddress sender{ntohl(from[i].sin_addr.s_addr), ntohs(from[i].sin_port)};
        const std::int64_t utime = readControl(headers[i].msg_hdr);
        auto message =
            assembler_.feed(sender, buffers_.data() + static_cast<std::size_t>(i) * kDatagramBytes,
                            headers[i].msg_len);
        if (message && !record(*message, utime)) return false;
      }
      if (count < static_cast<int>(kBatch)) return true;
    }
  }

  // The kernel's receive time and its running count of datagrams this socket dropped.
  std::int64_t readControl(msghdr& header) {
    std::int64_t utime = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&header); c != nullptr; c = CMSG_NXTHDR(&header, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        kernel_drops_ = std::max<std::int64_t>(kernel_drops_, drops);
      } else if (c->cmsg_type == SCM_TIMESTAMP) {
        timeval stamp{};
        std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
        utime = std::int64_t{stamp.tv_sec} * 1000000 + stamp.tv_usec;
      }
    }
    return utime != 0 ? utime : wallMicros();
  }

  bool record(const rec::WireMessage& message, std::int64_t utime) {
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
    if (bus_ && message.channel == node::kChannelTruth) onTruth(sender, message);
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
        {"recorded", ledger_.messages()},
        {"lost", ledger_.lost()},
        {"kernel_drops", kernel_drops_},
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
            {"messages", ledger_.messages()},
            {"lost", ledger_.lost()},
            {"kernel_drops", kernel_drops_},
            {"malformed_datagrams", assembler_.malformed()},
            {"abandoned_long_messages", assembler_.abandoned()},
            {"socket_buffer_bytes", socket_.bufferBytes()},
            {"senders", senders}};
  }

  int finish(int code, const std::string& error) {
    log_.reset();  // closes the file
    if (!error.empty()) std::cerr << kProgram << ": error: " << error << std::endl;
    if (!options_.summary_json.empty()) {
      std::ofstream(options_.summary_json) << summary().dump(2) << "\n";
    }
    if (!options_.quiet || ledger_.lost() > 0 || kernel_drops_ > 0) {
      std::cerr << kProgram << ": " << ledger_.messages() << " messages from "
                << ledger_.senders().size() << " senders into " << options_.out << "; lost "
                << ledger_.lost() << ", kernel drops " << kernel_drops_ << ", malformed datagrams "
                << assembler_.malformed() << std::endl;
    }
    return code;
  }

  Options options_;
  BusSocket socket_;
  std::unique_ptr<lcm::LogFile> log_;
  std::unique_ptr<node::Bus> bus_;
  std::vector<std::uint8_t> buffers_;
  std::vector<std::uint8_t> controls_;
  rec::Reassembler assembler_;
  rec::SenderLedger ledger_;
  std::int64_t kernel_drops_ = 0;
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
    std::string url = args.str("lcm-url");
    if (url.empty() && std::getenv("LCM_DEFAULT_URL") != nullptr) {
      url = std::getenv("LCM_DEFAULT_URL");
    }
    node::installStopSignals();
    Recorder recorder(options, url);
    return recorder.run();
  } catch (const std::exception& error) {
    std::cerr << kProgram << ": error: " << error.what() << std::endl;
    return 1;
  }
}
