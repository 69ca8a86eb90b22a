#pragma once
// Thin wrapper over lcm::LCM for the nodes: typed subscriptions that decode defensively
// (an undecodable message is reported, never a crash) with unlimited queues, because
// LCM's default of 30 silently drops the newest messages in lockstep bursts.

#include <climits>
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

class Bus {
 public:
  // Empty url: LCM_DEFAULT_URL or LCM's default. Throws std::runtime_error if LCM fails.
  Bus(const std::string& program, const std::string& url);
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  lcm::LCM& lcm() { return lcm_; }
  BadInputReport& report() { return report_; }
  const std::string& program() const { return program_; }

  template <class Msg>
  void publish(const std::string& channel, const Msg& msg) {
    if (lcm_.publish(channel, &msg) != 0) {
      report_.reject("publish:" + channel, "lcm publish failed on " + channel);
    }
  }

  // Calls `handler(msg, channel)` for each message on `channel` (an LCM regex) that
  // decodes as Msg; counts and reports the others.
  template <class Msg>
  void subscribe(const std::string& channel,
                 std::function<void(const Msg&, const std::string&)> handler) {
    auto holder = std::make_unique<Handler<Msg>>(this, std::move(handler));
    lcm::Subscription* sub = lcm_.subscribeFunction(channel, &Handler<Msg>::dispatch, holder.get());
    if (sub == nullptr) throw std::runtime_error("cannot subscribe to " + channel);
    sub->setQueueCapacity(0);
    handlers_.push_back(std::move(holder));
  }

  // Handles messages for up to timeout_ms; returns the number handled (0 on timeout, or
  // when a signal cut the wait short). Throws std::runtime_error if LCM fails.
  int handleFor(int timeout_ms);

 private:
  // LCM's subscribe(channel, &Class::method, object) calls the handler through a pointer
  // to member function; GCC 12's -fsanitize=vptr miscompiles that call (it reports "member
  // access within address ... which does not point to an object of type
  // LCMMHUntypedSubscription" at lcm-cpp-impl.hpp:98, then jumps to a bad address; a plain
  // -fsanitize=vptr build of a 15-line program does the same). subscribeFunction calls a
  // plain function pointer, so every handler goes through a static `dispatch` instead.
  struct HandlerBase {
    virtual ~HandlerBase() = default;
  };
  template <class Msg>
  struct Handler : HandlerBase {
    Handler(Bus* bus_in, std::function<void(const Msg&, const std::string&)> fn_in)
        : bus(bus_in), fn(std::move(fn_in)) {}
    static void dispatch(const lcm::ReceiveBuffer* rbuf, const std::string& channel,
                         Handler* self) {
      self->onMessage(rbuf, channel);
    }
    void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
      Msg msg;
      if (!decodeMessage(msg, rbuf->data, rbuf->data_size)) {
        bus->report_.reject("undecodable:" + channel, std::to_string(rbuf->data_size) +
                                                          " bytes on " + channel +
                                                          " are not a valid " + Msg::getTypeName() +
                                                          " (wrong type, fingerprint or length)");
        return;
      }
      if constexpr (HasUtime<Msg>::value) {
        // Sim time starts at 0: a negative stamp is corrupt, and the nodes that queue
        // messages by their stamp (coach, planners) would apply it at once.
        if (msg.utime < 0) {
          bus->report_.reject("negative_time:" + channel, Msg::getTypeName() + std::string(" on ") +
                                                              channel + " has negative utime " +
                                                              std::to_string(msg.utime));
          return;
        }
      }
      fn(msg, channel);
    }
    Bus* bus;
    std::function<void(const Msg&, const std::string&)> fn;
  };

  std::string program_;
  lcm::LCM lcm_;
  BadInputReport report_;
  std::vector<std::unique_ptr<HandlerBase>> handlers_;
};

}  // namespace navbench::node
