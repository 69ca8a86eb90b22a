#pragma once
// Thin wrapper over lcm::LCM for the nodes: typed subscriptions that decode defensively
// (an undecodable message is reported, never a crash) with unlimited queues, because
// LCM's default of 30 silently drops the newest messages in lockstep bursts.
//
// Messages are read from a multicast socket of the Bus's own (multicast_socket.hpp), in
// LCM's wire format, and published through LCM.
//
// A bus may be split in two (docs/lockstep.md, "The uplink"): the channels that only the
// simulator reads (SYNC, COMMANDS_*, SIM_CONTROL) then travel on a second LCM URL, the
// uplink, so the participants' sockets no longer wake for each other's SYNCs and commands.
// Bus routes every publish and subscription by channel, so a node never knows.

#include <climits>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "navbench/node/bad_input.hpp"
#include "navbench/node/string_lengths.hpp"

namespace navbench::node {

// Decodes `size` bytes into `msg`; false for bytes that are not a valid Msg. lcm-gen's C++
// decoders throw std::length_error for a string whose length field is 0 or negative (they
// call assign(p, len - 1)), and a length of INT32_MIN makes them read 2 GB past the buffer
// (string_lengths.hpp checks that before decoding), so hostile bytes would otherwise end
// the process; every decode of bus or log input goes through here (docs/reliability.md).
template <class Msg>
bool decodeMessage(Msg& msg, const void* data, std::size_t size) noexcept {
  if (size > static_cast<std::size_t>(INT_MAX)) return false;
  if (hasBadStringLength<Msg>(data, size)) return false;
  try {
    return msg.decode(data, 0, static_cast<int>(size)) >= 0;
  } catch (const std::exception&) {
    return false;
  }
}

// Whether a message type has a top-level `utime` (sim time, us; every channel type has).
template <class Msg, class = void>
struct HasUtime : std::false_type {};
template <class Msg>
struct HasUtime<Msg, std::void_t<decltype(std::declval<const Msg&>().utime)>> : std::true_type {};

// The environment variable that names the uplink's LCM URL; unset or empty: one bus.
extern const char* const kUplinkUrlVariable;

// Whether `channel` travels on the uplink of a split bus.
bool isUplinkChannel(const std::string& channel);

// The uplink URL from the environment ("" when the bus is not split).
std::string uplinkUrlFromEnvironment();

class MulticastSocket;

class Bus {
 public:
  // Empty url: LCM_DEFAULT_URL or LCM's default. Empty uplink_url: one bus for every
  // channel. Throws std::runtime_error if LCM or a socket fails.
  Bus(const std::string& program, const std::string& url,
      const std::string& uplink_url = uplinkUrlFromEnvironment());
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // What to wait on (poll) before handleFor(0): a socket per side subscribed to.
  std::vector<int> fileDescriptors();
  bool split() const { return uplink_ != nullptr; }
  BadInputReport& report() { return report_; }
  const std::string& program() const { return program_; }

  template <class Msg>
  void publish(const std::string& channel, const Msg& msg) {
    // The uplink gets a copy of every status: it is how navbench-record knows whose the
    // uplink sender is, and that it has all of its messages (docs/recording.md). The copy
    // goes first, so a recorder that has seen the bus's copy can have the uplink's too.
    if (uplink_ && channel == kStatusChannel) uplink_->publish(channel, &msg);
    if (lcmFor(channel).publish(channel, &msg) != 0) {
      report_.reject("publish:" + channel, "lcm publish failed on " + channel);
    }
  }

  // Raw bytes, for tests and fuzzers that send what no type would encode.
  void publishBytes(const std::string& channel, const void* data, unsigned size) {
    lcmFor(channel).publish(channel, data, size);
  }

  // Calls `handler(msg, channel)` for each message on `channel` (an LCM regex) that
  // decodes as Msg; counts and reports the others. A pattern names channels of one side
  // of a split bus only ("COMMANDS_(BLUE|YELLOW)" is the uplink's); one that matches
  // channels of both is refused with std::invalid_argument.
  template <class Msg>
  void subscribe(const std::string& channel,
                 std::function<void(const Msg&, const std::string&)> handler) {
    addSubscription(channel, sideOf(channel), decoding<Msg>(std::move(handler)));
  }

  // PROCESS_STATUS from the uplink's copies on a split bus (from the bus otherwise): for
  // the simulator, which then reads nothing else of the bus and needs no socket on it.
  template <class Msg>
  void subscribeStatusOnUplink(std::function<void(const Msg&, const std::string&)> handler) {
    addSubscription(kStatusChannel, uplink_ ? Side::kUplink : Side::kBus,
                    decoding<Msg>(std::move(handler)));
  }

  // Handles every message that arrives within timeout_ms (0: what is queued); returns the
  // number handled (0 on timeout, or when a signal cut the wait short). Throws
  // std::runtime_error if waiting fails.
  int handleFor(int timeout_ms);

 private:
  static constexpr const char* kStatusChannel = "PROCESS_STATUS";
  enum class Side { kBus, kUplink };
  // A message's payload and channel, to be decoded and handled.
  using RawHandler = std::function<void(const std::uint8_t*, std::size_t, const std::string&)>;
  struct Subscription {
    std::string pattern;
    Side side;
    RawHandler handle;
  };
  struct Receiver;  // a side's socket, its reassembly and its channel routes
  // A subscription through LCM itself, for URLs other than udpm:// (memq:// in tests).
  // LCM's subscribe(channel, &Class::method, object) calls the handler through a pointer
  // to member function; GCC 12's -fsanitize=vptr miscompiles that call (it reports "member
  // access within address ... which does not point to an object of type
  // LCMMHUntypedSubscription" at lcm-cpp-impl.hpp:98, then jumps to a bad address).
  // subscribeFunction calls a plain function pointer, so the handler is a static function.
  struct LcmSubscription {
    RawHandler handle;
    static void dispatch(const lcm::ReceiveBuffer* rbuf, const std::string& channel,
                         LcmSubscription* self) {
      self->handle(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size, channel);
    }
  };

  lcm::LCM& lcmFor(const std::string& channel) {
    return uplink_ && isUplinkChannel(channel) ? *uplink_ : lcm_;
  }
  Side sideOf(const std::string& pattern) const;
  void addSubscription(const std::string& pattern, Side side, RawHandler handle);
  int drain(Receiver& receiver);

  template <class Msg>
  RawHandler decoding(std::function<void(const Msg&, const std::string&)> fn) {
    return [this, fn = std::move(fn)](const std::uint8_t* data, std::size_t size,
                                      const std::string& channel) {
      Msg msg;
      if (!decodeMessage(msg, data, size)) {
        report_.reject("undecodable:" + channel, std::to_string(size) + " bytes on " + channel +
                                                     " are not a valid " + Msg::getTypeName() +
                                                     " (wrong type, fingerprint or length)");
        return;
      }
      if constexpr (HasUtime<Msg>::value) {
        // Sim time starts at 0: a negative stamp is corrupt, and the nodes that queue
        // messages by their stamp (coach, planners) would apply it at once.
        if (msg.utime < 0) {
          report_.reject("negative_time:" + channel, Msg::getTypeName() + std::string(" on ") +
                                                         channel + " has negative utime " +
                                                         std::to_string(msg.utime));
          return;
        }
      }
      fn(msg, channel);
    };
  }

  std::string program_;
  std::string url_;
  std::string uplink_url_;
  // LCM publishes (it never receives here: nothing subscribes through it, so it opens no
  // receiving socket and starts no thread).
  lcm::LCM lcm_;
  std::unique_ptr<lcm::LCM> uplink_;  // null: one bus
  std::vector<Subscription> subscriptions_;
  std::unique_ptr<Receiver> bus_receiver_;     // opened by the first subscription
  std::unique_ptr<Receiver> uplink_receiver_;  // on a split bus
  bool own_sockets_ = true;                    // false: LCM receives (not a udpm:// URL)
  std::vector<std::unique_ptr<LcmSubscription>> lcm_subscriptions_;
  BadInputReport report_;
};

}  // namespace navbench::node
