#pragma once
// Small IPv4 UDP sockets for the league's protocols: multicast senders and receivers
// (vision, referee) and unicast request/answer ports (robot and simulator control).
// Setup failures throw std::runtime_error naming the address (a bad option or a busy
// port is misuse, caught in main); sending and receiving report as values.

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace navbench::ssl {

struct UdpAddress {
  sockaddr_in address{};
  std::string str() const;  // "127.0.0.1:10301"
};

/// "A.B.C.D" and a port; throws std::invalid_argument for a bad address or port.
UdpAddress udpAddress(const std::string& ipv4, int port);

struct Datagram {
  std::string bytes;
  UdpAddress from;
};

class UdpSocket {
 public:
  /// A socket bound to `bind_ipv4:port` (port 0: any free one), for request/answer traffic.
  static UdpSocket bound(const std::string& bind_ipv4, int port);
  /// A receiver joined to `group:port` on the interface `interface_ipv4` (empty: any).
  static UdpSocket multicastReceiver(const std::string& group, int port,
                                     const std::string& interface_ipv4);
  /// A sender for multicast (loopback delivery on, so local clients hear it) with `ttl`,
  /// out of `interface_ipv4` (empty: the route's).
  static UdpSocket multicastSender(int ttl, const std::string& interface_ipv4);

  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  int fd() const { return fd_; }
  int localPort() const;

  /// false when the kernel refused the datagram.
  bool sendTo(const UdpAddress& to, const std::string& bytes) const;
  /// One waiting datagram, or nullopt when none is (never blocks).
  std::optional<Datagram> receive() const;

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace navbench::ssl
