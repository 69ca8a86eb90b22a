#include "navbench/node/bus.hpp"

#include <poll.h>
#include <regex.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>

#include "navbench/node/multicast_socket.hpp"

namespace navbench::node {

const char* const kUplinkUrlVariable = "NAVBENCH_UPLINK_URL";

namespace {

// Only the simulator reads these (and the recorder, which has sockets of its own). A
// participant's commands and its SYNC share the uplink, so they keep their order.
constexpr std::array<const char*, 4> kUplinkChannels = {"SYNC", "COMMANDS_BLUE", "COMMANDS_YELLOW",
                                                        "SIM_CONTROL"};
// Every other channel of docs/lcm_channels.md, to check subscription patterns against.
constexpr std::array<const char*, 10> kDownlinkChannels = {
    "VISION",  "SIM_TRUTH",  "PROCESS_STATUS", "NAV_TASK",      "NAV_TELEMETRY",
    "REFEREE", "GAME_EVENT", "TASK_EVENT",     "LCM_SELF_TEST", "REFEREE_COMMAND"};

std::unique_ptr<lcm::LCM> openLcm(const std::string& url, const char* what) {
  auto lcm = std::make_unique<lcm::LCM>(url);
  if (!lcm->good()) {
    throw std::runtime_error(std::string("cannot open the LCM ") + what +
                             (url.empty() ? std::string(" (default URL)") : " at " + url));
  }
  return lcm;
}

// A subscription pattern as LCM reads it: a POSIX extended regular expression that must
// match the whole channel name. (POSIX regex rather than std::regex: GCC 12 warns about
// std::regex's own internals under -fsanitize=address -Werror.)
class ChannelPattern {
 public:
  explicit ChannelPattern(const std::string& pattern) {
    const std::string whole = "^(" + pattern + ")$";
    if (regcomp(&compiled_, whole.c_str(), REG_EXTENDED | REG_NOSUB) != 0) {
      throw std::invalid_argument("'" + pattern + "' is no valid channel pattern");
    }
  }
  ~ChannelPattern() { regfree(&compiled_); }
  ChannelPattern(const ChannelPattern&) = delete;
  ChannelPattern& operator=(const ChannelPattern&) = delete;
  bool matches(const std::string& channel) const {
    return regexec(&compiled_, channel.c_str(), 0, nullptr, 0) == 0;
  }

 private:
  regex_t compiled_{};
};

}  // namespace

bool isUplinkChannel(const std::string& channel) {
  for (const char* name : kUplinkChannels) {
    if (channel == name) return true;
  }
  return false;
}

std::string uplinkUrlFromEnvironment() {
  const char* url = std::getenv(kUplinkUrlVariable);
  return url != nullptr ? std::string(url) : std::string();
}

constexpr std::size_t kMaxRoutes = 256;

struct Bus::Receiver {
  Receiver(const std::string& url, Side side_in)
      : side(side_in), socket(busAddress(url), receiveBufferBytes(url)) {}
  // The URL's recv_buf_size, or 2 MB (what LCM asks for when the URL names none).
  static long long receiveBufferBytes(const std::string& url) {
    const long long asked = busAddress(url).recv_buf_bytes;
    return asked > 0 ? asked : 2LL * 1024 * 1024;
  }
  Side side;
  MulticastSocket socket;
  recorder::Reassembler assembler;
  // Each channel seen so far, with the subscriptions whose pattern matches it.
  std::map<std::string, std::vector<std::size_t>> routes;
};

Bus::Bus(const std::string& program, const std::string& url, const std::string& uplink_url)
    : program_(program), url_(url), uplink_url_(uplink_url), lcm_(url), report_(program) {
  if (!lcm_.good()) {
    throw std::runtime_error("cannot open the LCM bus" +
                             (url.empty() ? std::string(" (default URL)") : " at " + url));
  }
  // udpm:// (LCM's UDP multicast, every bus of a run) is read from sockets of our own;
  // anything else (memq:// in the unit tests) through LCM.
  const std::string resolved = resolvedBusUrl(url);
  own_sockets_ = resolved.empty() || resolved.rfind("udpm://", 0) == 0;
  if (!uplink_url.empty()) {
    if (!own_sockets_ || uplink_url.rfind("udpm://", 0) != 0) {
      throw std::invalid_argument("a split bus needs udpm:// URLs, not " + resolved + " and " +
                                  uplink_url);
    }
    uplink_ = openLcm(uplink_url, "uplink");
  }
}

Bus::~Bus() = default;

Bus::Side Bus::sideOf(const std::string& pattern) const {
  if (!uplink_) return Side::kBus;
  const ChannelPattern matcher(pattern);
  bool up = false;
  bool down = false;
  for (const char* name : kUplinkChannels) up = up || matcher.matches(name);
  for (const char* name : kDownlinkChannels) down = down || matcher.matches(name);
  if (up && down) {
    throw std::invalid_argument("the subscription '" + pattern +
                                "' matches channels of both the bus and its uplink");
  }
  return up ? Side::kUplink : Side::kBus;
}

void Bus::addSubscription(const std::string& pattern, Side side, RawHandler handle) {
  if (!own_sockets_) {
    auto holder = std::make_unique<LcmSubscription>(LcmSubscription{std::move(handle)});
    lcm::Subscription* sub =
        lcm_.subscribeFunction(pattern, &LcmSubscription::dispatch, holder.get());
    if (sub == nullptr) throw std::runtime_error("cannot subscribe to " + pattern);
    sub->setQueueCapacity(0);  // LCM's default of 30 drops the newest in bursts
    lcm_subscriptions_.push_back(std::move(holder));
    return;
  }
  const ChannelPattern valid(pattern);  // a bad pattern is refused here, not at a message
  std::unique_ptr<Receiver>& receiver = side == Side::kUplink ? uplink_receiver_ : bus_receiver_;
  if (!receiver)
    receiver = std::make_unique<Receiver>(side == Side::kUplink ? uplink_url_ : url_, side);
  subscriptions_.push_back({pattern, side, std::move(handle)});
  receiver->routes.clear();  // recomputed with the new pattern as channels come
}

std::vector<int> Bus::fileDescriptors() {
  if (!own_sockets_) return {lcm_.getFileno()};
  std::vector<int> fds;
  if (uplink_receiver_) fds.push_back(uplink_receiver_->socket.fd());
  if (bus_receiver_) fds.push_back(bus_receiver_->socket.fd());
  return fds;
}

int Bus::drain(Receiver& receiver) {
  int handled = 0;
  receiver.socket.readAll([&](const Datagram& datagram) {
    auto message = receiver.assembler.feed(datagram.sender, datagram.data, datagram.size);
    if (!message) return true;
    auto route = receiver.routes.find(message->channel);
    if (route == receiver.routes.end()) {
      std::vector<std::size_t> matching;
      for (std::size_t i = 0; i < subscriptions_.size(); ++i) {
        const Subscription& sub = subscriptions_[i];
        // LCM matches a subscription's pattern against the whole channel name.
        if (sub.side == receiver.side && ChannelPattern(sub.pattern).matches(message->channel)) {
          matching.push_back(i);
        }
      }
      // A sender spraying channel names must not grow the table without bound.
      if (receiver.routes.size() >= kMaxRoutes) receiver.routes.clear();
      route = receiver.routes.emplace(message->channel, std::move(matching)).first;
    }
    for (const std::size_t i : route->second) {
      subscriptions_[i].handle(message->payload.data(), message->payload.size(), message->channel);
      ++handled;
    }
    return true;
  });
  return handled;
}

int Bus::handleFor(int timeout_ms) {
  if (!own_sockets_) {
    errno = 0;
    const int status = lcm_.handleTimeout(timeout_ms);
    if (status < 0 && errno != EINTR) throw std::runtime_error("LCM handle failed");
    return status < 0 ? 0 : status;
  }
  std::array<pollfd, 2> wait{};
  nfds_t count = 0;
  // The uplink first: what a participant sent there belongs to a frame older than the
  // simulator's next one on the bus.
  std::array<Receiver*, 2> receivers = {uplink_receiver_.get(), bus_receiver_.get()};
  std::array<Receiver*, 2> polled{};
  for (Receiver* receiver : receivers) {
    if (receiver == nullptr) continue;
    wait[count] = pollfd{receiver->socket.fd(), POLLIN, 0};
    polled[count++] = receiver;
  }
  const int ready = poll(wait.data(), count, timeout_ms);
  if (ready < 0) {
    // A signal interrupts poll() whatever SA_RESTART says. That is no bus failure:
    // SIGINT/SIGTERM only set the stop flag (installStopSignals), and every caller's loop
    // checks stopRequested(). Throwing here made a stopped node exit with an error
    // instead of stopping cleanly.
    if (errno == EINTR) return 0;
    throw std::runtime_error(std::string("waiting on the LCM bus failed: ") + std::strerror(errno));
  }
  int handled = 0;
  for (nfds_t i = 0; i < count; ++i) {
    if ((wait[i].revents & POLLIN) != 0) handled += drain(*polled[i]);
  }
  return handled;
}

}  // namespace navbench::node
