#pragma once
// A UDP socket joined to an LCM bus's multicast group: what node::Bus receives with and
// navbench-record records from. LCM's own receiver reads each datagram on a thread of its
// own and then wakes the handling thread through a pipe, two wake-ups per message; reading
// the socket from the thread that handles the message takes one (docs/performance.md).

#include <netinet/in.h>
#include <sys/socket.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "navbench/recorder/lcm_wire.hpp"

namespace navbench::node {

// One datagram as read: who sent it, its bytes (valid during the callback) and the
// kernel's receive time in microseconds since the epoch (0 if the kernel gave none).
struct Datagram {
  recorder::SenderAddress sender;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::int64_t kernel_utime = 0;
};

class MulticastSocket {
 public:
  static constexpr std::size_t kBatch = 64;
  static constexpr std::size_t kDatagramBytes = 65536;

  // Binds the group and port (shared with every other member, as LCM's receivers do) and
  // asks for a kernel buffer of recv_buf_bytes (root may exceed net.core.rmem_max).
  // Throws std::runtime_error when the system refuses, std::invalid_argument for a group
  // that is no IPv4 address.
  MulticastSocket(const recorder::UdpmAddress& address, long long recv_buf_bytes);
  ~MulticastSocket();
  MulticastSocket(const MulticastSocket&) = delete;
  MulticastSocket& operator=(const MulticastSocket&) = delete;

  int fd() const { return fd_; }
  int bufferBytes() const { return buffer_bytes_; }
  // The kernel's running count of datagrams this socket dropped for want of room.
  std::int64_t kernelDrops() const { return kernel_drops_; }

  // Reads every queued datagram without waiting, in arrival order, calling on_datagram
  // for each; stops early (returning false) when on_datagram returns false.
  bool readAll(const std::function<bool(const Datagram&)>& on_datagram);

 private:
  int fd_ = -1;
  int buffer_bytes_ = 0;
  std::int64_t kernel_drops_ = 0;
  std::vector<std::uint8_t> buffers_;
  std::vector<std::uint8_t> controls_;
  // recvmmsg's headers, pointing into the buffers above: set up once, not per read (the
  // socket is read several times a frame).
  std::vector<mmsghdr> headers_;
  std::vector<iovec> vectors_;
  std::vector<sockaddr_in> from_;
};

// The URL a node's bus option names: itself, or LCM_DEFAULT_URL when empty ("" when that
// is unset too: LCM's default).
std::string resolvedBusUrl(const std::string& url);

// The udpm address an LCM URL names; an empty URL is LCM_DEFAULT_URL, or LCM's default.
recorder::UdpmAddress busAddress(const std::string& url);

}  // namespace navbench::node
