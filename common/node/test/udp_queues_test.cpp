#include "navbench/node/udp_queues.hpp"

#include <gtest/gtest.h>

namespace navbench::node {
namespace {

// Two LCM sockets (port 0x1DF3 = 7667) and one other, as /proc/net/udp prints them.
constexpr const char* kSample =
    "   sl  local_address rem_address   st tx_queue rx_queue tr tm->when retrnsmt   uid  "
    "timeout inode ref pointer drops\n"
    "  123: 00000000:1DF3 00000000:0000 07 00000000:00000300 00:00000000 00000000     0     "
    "   0 4242 2 0000000000000000 0\n"
    "  124: 00000000:1DF3 00000000:0000 07 00000000:0001F400 00:00000000 00000000     0     "
    "   0 4243 2 0000000000000000 17\n"
    "  200: 0100007F:0035 00000000:0000 07 00000000:00000000 00:00000000 00000000     0     "
    "   0 99 2 0000000000000000 0\n"
    "garbage line\n";

TEST(UdpQueues, ParsesPortsQueuesAndDrops) {
  const auto sockets = parseProcNetUdp(kSample);
  ASSERT_EQ(sockets.size(), 3u);
  EXPECT_EQ(sockets[0].local_port, 7667);
  EXPECT_EQ(sockets[0].rx_queue_bytes, 0x300);
  EXPECT_EQ(sockets[1].rx_queue_bytes, 128000);
  EXPECT_EQ(sockets[1].drops, 17);
  EXPECT_EQ(sockets[2].local_port, 53);
}

TEST(UdpQueues, PortFromLcmUrl) {
  EXPECT_EQ(lcmPortFromUrl("udpm://239.255.76.67:7667?ttl=0"), 7667);
  EXPECT_EQ(lcmPortFromUrl("udpm://239.255.76.67:7000"), 7000);
  EXPECT_EQ(lcmPortFromUrl(""), 7667);
  EXPECT_EQ(lcmPortFromUrl("udpm://239.255.76.67"), 7667);
}

}  // namespace
}  // namespace navbench::node
