#pragma once
// Kernel-level drop counting for a run's bus. On a private namespace /proc/self/net/udp
// lists every socket of the bus with its drop counter, so the simulator can say at the
// end whether any datagram was lost in the kernel.

#include <cstdint>
#include <string>
#include <vector>

namespace navbench::node {

struct UdpSocketQueue {
  int local_port = 0;
  std::int64_t rx_queue_bytes = 0;
  std::int64_t drops = 0;
};

// Parses the text of /proc/net/udp. Lines that do not parse are skipped.
std::vector<UdpSocketQueue> parseProcNetUdp(const std::string& text);

// The UDP port of an LCM udpm URL ("udpm://239.255.76.67:7667?ttl=0"); LCM's default
// (7667) for an empty URL or one without a port.
int lcmPortFromUrl(const std::string& url);

// Datagrams the kernel dropped on the bus's sockets (all of this namespace's sockets
// on the LCM ports: the bus's, and its uplink's on a split bus), counted from construction.
class UdpDrops {
 public:
  explicit UdpDrops(std::vector<int> ports);
  std::int64_t sinceStart() const;

 private:
  std::int64_t total() const;
  std::vector<int> ports_;
  std::int64_t baseline_;
};

}  // namespace navbench::node
