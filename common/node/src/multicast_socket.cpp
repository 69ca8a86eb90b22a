#include "navbench/node/multicast_socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace navbench::node {

namespace {

constexpr std::size_t kControlBytes = 128;

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

std::string resolvedBusUrl(const std::string& url) {
  if (!url.empty()) return url;
  const char* env = std::getenv("LCM_DEFAULT_URL");
  return env != nullptr ? std::string(env) : std::string();
}

recorder::UdpmAddress busAddress(const std::string& url) {
  return recorder::parseUdpmUrl(resolvedBusUrl(url));
}

MulticastSocket::MulticastSocket(const recorder::UdpmAddress& address, long long recv_buf_bytes)
    : buffers_(kBatch * kDatagramBytes),
      controls_(kBatch * kControlBytes),
      headers_(kBatch),
      vectors_(kBatch),
      from_(kBatch) {
  for (std::size_t i = 0; i < kBatch; ++i) {
    vectors_[i] = {buffers_.data() + i * kDatagramBytes, kDatagramBytes};
    headers_[i].msg_hdr.msg_name = &from_[i];
    headers_[i].msg_hdr.msg_iov = &vectors_[i];
    headers_[i].msg_hdr.msg_iovlen = 1;
    headers_[i].msg_hdr.msg_control = controls_.data() + i * kControlBytes;
  }
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) fail("socket");
  try {
    const int on = 1;
    // LCM's own receivers bind the same group and port with SO_REUSEADDR.
    if (setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) < 0) fail("SO_REUSEADDR");
    setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
    setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
    if (recv_buf_bytes > 0) {
      const int want = static_cast<int>(std::min<long long>(recv_buf_bytes, 1LL << 30));
      if (setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &want, sizeof want) < 0) {
        setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &want, sizeof want);
      }
    }
    socklen_t size = sizeof buffer_bytes_;
    getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer_bytes_, &size);
    sockaddr_in bind_to{};
    bind_to.sin_family = AF_INET;
    bind_to.sin_port = htons(static_cast<std::uint16_t>(address.port));
    if (inet_pton(AF_INET, address.group.c_str(), &bind_to.sin_addr) != 1) {
      throw std::invalid_argument("'" + address.group + "' is no IPv4 multicast address");
    }
    if (bind(fd_, reinterpret_cast<sockaddr*>(&bind_to), sizeof bind_to) < 0) fail("bind");
    ip_mreq join{};
    join.imr_multiaddr = bind_to.sin_addr;
    join.imr_interface.s_addr = htonl(INADDR_ANY);
    if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) < 0) {
      fail("joining " + address.group);
    }
  } catch (...) {
    close(fd_);
    throw;
  }
}

MulticastSocket::~MulticastSocket() { close(fd_); }

bool MulticastSocket::readAll(const std::function<bool(const Datagram&)>& on_datagram) {
  while (true) {
    for (mmsghdr& header : headers_) {  // recvmmsg shrinks these to what it filled in
      header.msg_hdr.msg_namelen = sizeof(sockaddr_in);
      header.msg_hdr.msg_controllen = kControlBytes;
    }
    const int count = recvmmsg(fd_, headers_.data(), kBatch, MSG_DONTWAIT, nullptr);
    if (count <= 0) return true;  // EAGAIN: the socket is empty (or EINTR)
    for (int i = 0; i < count; ++i) {
      Datagram datagram;
      datagram.sender = {ntohl(from_[i].sin_addr.s_addr), ntohs(from_[i].sin_port)};
      datagram.data = buffers_.data() + static_cast<std::size_t>(i) * kDatagramBytes;
      datagram.size = headers_[i].msg_len;
      msghdr& header = headers_[i].msg_hdr;
      for (cmsghdr* c = CMSG_FIRSTHDR(&header); c != nullptr; c = CMSG_NXTHDR(&header, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t drops = 0;
          std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
          kernel_drops_ = std::max<std::int64_t>(kernel_drops_, drops);
        } else if (c->cmsg_type == SCM_TIMESTAMP) {
          timeval stamp{};
          std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
          datagram.kernel_utime = std::int64_t{stamp.tv_sec} * 1000000 + stamp.tv_usec;
        }
      }
      if (!on_datagram(datagram)) return false;
    }
    if (count < static_cast<int>(kBatch)) return true;
  }
}

}  // namespace navbench::node
