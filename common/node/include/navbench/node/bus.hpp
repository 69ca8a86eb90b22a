#pragma once
// Thin wrapper over lcm::LCM for the nodes: typed subscriptions that decode defensively
// (an undecodable message is reported, never a crash) with unlimited queues, because
// LCM's default of 30 silently drops the newest messages in lockstep bursts.

#include <lcm/lcm-cpp.hpp>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "navbench/node/bad_input.hpp"

namespace navbench::node {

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
    lcm::Subscription* sub = lcm_.subscribe(channel, &Handler<Msg>::onMessage, holder.get());
    if (sub == nullptr) throw std::runtime_error("cannot subscribe to " + channel);
    sub->setQueueCapacity(0);
    handlers_.push_back(std::move(holder));
  }

  // Calls `handler(channel, payload_size)` for every message on the bus (any channel).
  void observeAll(std::function<void(const std::string&, std::size_t)> handler) {
    auto holder = std::make_unique<RawHandler>(std::move(handler));
    lcm::Subscription* sub = lcm_.subscribe(".*", &RawHandler::onMessage, holder.get());
    if (sub == nullptr) throw std::runtime_error("cannot subscribe to .*");
    sub->setQueueCapacity(0);
    handlers_.push_back(std::move(holder));
  }

  // Handles messages for up to timeout_ms; returns the number handled (0 on timeout).
  int handleFor(int timeout_ms);

 private:
  struct HandlerBase {
    virtual ~HandlerBase() = default;
  };
  template <class Msg>
  struct Handler : HandlerBase {
    Handler(Bus* bus_in, std::function<void(const Msg&, const std::string&)> fn_in)
        : bus(bus_in), fn(std::move(fn_in)) {}
    void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
      Msg msg;
      if (msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) {
        bus->report_.reject("undecodable:" + channel,
                            std::to_string(rbuf->data_size) + " bytes on " + channel +
                                " are not a valid " + Msg::getTypeName() +
                                " (wrong type, fingerprint or length)");
        return;
      }
      fn(msg, channel);
    }
    Bus* bus;
    std::function<void(const Msg&, const std::string&)> fn;
  };

  struct RawHandler : HandlerBase {
    explicit RawHandler(std::function<void(const std::string&, std::size_t)> fn_in)
        : fn(std::move(fn_in)) {}
    void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
      fn(channel, rbuf->data_size);
    }
    std::function<void(const std::string&, std::size_t)> fn;
  };

  std::string program_;
  lcm::LCM lcm_;
  BadInputReport report_;
  std::vector<std::unique_ptr<HandlerBase>> handlers_;
};

}  // namespace navbench::node
