// node::Bus's split (docs/lockstep.md, "The uplink"): which channels travel on the uplink,
// and the misuse it refuses. The routing itself runs on a real bus in the integration tests
// (test_runner.py checks each sender's channels); nothing here touches a network.
#include "navbench/node/bus.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "nbmsg/sync_t.hpp"

namespace navbench::node {
namespace {

TEST(BusUplink, CarriesWhatOnlyTheSimulatorReads) {
  for (const char* channel : {"SYNC", "COMMANDS_BLUE", "COMMANDS_YELLOW", "SIM_CONTROL"}) {
    EXPECT_TRUE(isUplinkChannel(channel)) << channel;
  }
  for (const char* channel : {"VISION", "SIM_TRUTH", "REFEREE", "NAV_TELEMETRY", "NAV_TASK",
                              "PROCESS_STATUS", "TASK_EVENT", "COMMANDS", "SYNC_"}) {
    EXPECT_FALSE(isUplinkChannel(channel)) << channel;
  }
}

TEST(BusUplink, ASplitBusNeedsMulticastUrls) {
  EXPECT_THROW(Bus("bus_test", "memq://", "memq://"), std::invalid_argument);
  EXPECT_THROW(Bus("bus_test", "memq://", "udpm://239.255.76.67:7668?ttl=0"),
               std::invalid_argument);
}

// Checked before any socket opens (and a udpm:// Bus opens none until a subscription is
// taken): nothing here reaches a network.
TEST(BusUplink, ABadPatternIsRefusedWhenSubscribing) {
  Bus bus("bus_test", "udpm://239.255.76.67:7667?ttl=0", "");
  EXPECT_THROW(
      bus.subscribe<nbmsg::sync_t>("SYNC(", [](const nbmsg::sync_t&, const std::string&) {}),
      std::invalid_argument);
  EXPECT_TRUE(bus.fileDescriptors().empty());
  Bus split("bus_test", "udpm://239.255.76.67:7667?ttl=0", "udpm://239.255.76.67:7668?ttl=0");
  EXPECT_THROW(
      split.subscribe<nbmsg::sync_t>(".*", [](const nbmsg::sync_t&, const std::string&) {}),
      std::invalid_argument);  // both sides' channels: say which
  EXPECT_TRUE(split.fileDescriptors().empty());
}

TEST(BusUplink, OneBusTakesEveryChannelItself) {
  Bus bus("bus_test", "memq://", "");
  EXPECT_FALSE(bus.split());
  int syncs = 0;
  bus.subscribe<nbmsg::sync_t>("SYNC", [&](const nbmsg::sync_t&, const std::string&) { ++syncs; });
  nbmsg::sync_t sync{};
  sync.participant = "a";
  bus.publish("SYNC", sync);
  while (bus.handleFor(0) > 0) {
  }
  EXPECT_EQ(syncs, 1);
}

}  // namespace
}  // namespace navbench::node
