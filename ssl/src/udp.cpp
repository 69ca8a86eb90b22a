#include "navbench/ssl/udp.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace navbench::ssl {

namespace {

// Larger than any UDP payload, so no datagram is ever cut.
constexpr std::size_t kMaxDatagramBytes = 65536;
// The kernel buffers bursts of vision and commands while the node is busy.
constexpr int kSocketBufferBytes = 4 << 20;

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

int openSocket() {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) fail("socket");
  const int on = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  const int size = kSocketBufferBytes;
  if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size) < 0) {
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  }
  return fd;
}

in_addr interfaceAddress(const std::string& ipv4) {
  in_addr address{};
  address.s_addr = htonl(INADDR_ANY);
  if (!ipv4.empty() && inet_pton(AF_INET, ipv4.c_str(), &address) != 1) {
    throw std::invalid_argument("'" + ipv4 + "' is no IPv4 interface address");
  }
  return address;
}

}  // namespace

std::string UdpAddress::str() const {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(address.sin_port));
}

UdpAddress udpAddress(const std::string& ipv4, int port) {
  if (port < 0 || port > 65535) {
    throw std::invalid_argument("port " + std::to_string(port) + " is outside 0..65535");
  }
  UdpAddress out;
  out.address.sin_family = AF_INET;
  out.address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, ipv4.c_str(), &out.address.sin_addr) != 1) {
    throw std::invalid_argument("'" + ipv4 + "' is no IPv4 address");
  }
  return out;
}

UdpSocket UdpSocket::bound(const std::string& bind_ipv4, int port) {
  const UdpAddress at = udpAddress(bind_ipv4, port);
  UdpSocket socket(openSocket());
  if (bind(socket.fd_, reinterpret_cast<const sockaddr*>(&at.address), sizeof at.address) < 0) {
    fail("binding UDP " + at.str());
  }
  return socket;
}

UdpSocket UdpSocket::multicastReceiver(const std::string& group, int port,
                                       const std::string& interface_ipv4) {
  const UdpAddress at = udpAddress(group, port);
  if (!IN_MULTICAST(ntohl(at.address.sin_addr.s_addr))) {
    throw std::invalid_argument("'" + group + "' is no multicast group");
  }
  UdpSocket socket(openSocket());
  if (bind(socket.fd_, reinterpret_cast<const sockaddr*>(&at.address), sizeof at.address) < 0) {
    fail("binding UDP " + at.str());
  }
  ip_mreq join{};
  join.imr_multiaddr = at.address.sin_addr;
  join.imr_interface = interfaceAddress(interface_ipv4);
  if (setsockopt(socket.fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) < 0) {
    fail("joining multicast group " + group);
  }
  return socket;
}

UdpSocket UdpSocket::multicastSender(int ttl, const std::string& interface_ipv4) {
  UdpSocket socket(openSocket());
  const unsigned char loop = 1;
  const auto hops = static_cast<unsigned char>(ttl);
  setsockopt(socket.fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
  if (setsockopt(socket.fd_, IPPROTO_IP, IP_MULTICAST_TTL, &hops, sizeof hops) < 0) {
    fail("multicast TTL " + std::to_string(ttl));
  }
  if (!interface_ipv4.empty()) {
    const in_addr address = interfaceAddress(interface_ipv4);
    if (setsockopt(socket.fd_, IPPROTO_IP, IP_MULTICAST_IF, &address, sizeof address) < 0) {
      fail("multicast interface " + interface_ipv4);
    }
  }
  return socket;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

int UdpSocket::localPort() const {
  sockaddr_in address{};
  socklen_t size = sizeof address;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &size) < 0) return -1;
  return ntohs(address.sin_port);
}

bool UdpSocket::sendTo(const UdpAddress& to, const std::string& bytes) const {
  const ssize_t sent = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                                reinterpret_cast<const sockaddr*>(&to.address), sizeof to.address);
  return sent == static_cast<ssize_t>(bytes.size());
}

std::optional<Datagram> UdpSocket::receive() const {
  Datagram datagram;
  datagram.bytes.resize(kMaxDatagramBytes);
  socklen_t size = sizeof datagram.from.address;
  const ssize_t got = ::recvfrom(fd_, datagram.bytes.data(), datagram.bytes.size(), MSG_DONTWAIT,
                                 reinterpret_cast<sockaddr*>(&datagram.from.address), &size);
  if (got < 0) return std::nullopt;
  datagram.bytes.resize(static_cast<std::size_t>(got));
  return datagram;
}

}  // namespace navbench::ssl
