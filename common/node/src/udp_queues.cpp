#include "navbench/node/udp_queues.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <utility>

namespace navbench::node {

std::vector<UdpSocketQueue> parseProcNetUdp(const std::string& text) {
  // "sl local_address rem_address st tx_queue:rx_queue tr tm->when retrnsmt uid timeout
  //  inode ref pointer drops", addresses as HEXIP:HEXPORT, queues in hex bytes.
  std::vector<UdpSocketQueue> out;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);  // header
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string sl, local, remote, state, queues, tr, retrnsmt, uid, timeout, inode, ref, pointer,
        drops;
    if (!(fields >> sl >> local >> remote >> state >> queues >> tr >> retrnsmt >> uid >> timeout >>
          inode >> ref >> pointer >> drops)) {
      continue;
    }
    const auto colon = local.find(':');
    const auto qcolon = queues.find(':');
    if (colon == std::string::npos || qcolon == std::string::npos) continue;
    try {
      UdpSocketQueue socket;
      socket.local_port = std::stoi(local.substr(colon + 1), nullptr, 16);
      socket.rx_queue_bytes = std::stoll(queues.substr(qcolon + 1), nullptr, 16);
      socket.drops = std::stoll(drops);
      out.push_back(socket);
    } catch (const std::exception&) {
      continue;
    }
  }
  return out;
}

int lcmPortFromUrl(const std::string& url) {
  constexpr int kLcmDefaultPort = 7667;
  const auto scheme = url.find("://");
  if (scheme == std::string::npos) return kLcmDefaultPort;
  const std::string rest = url.substr(scheme + 3);
  const std::string hostport = rest.substr(0, rest.find('?'));
  const auto colon = hostport.rfind(':');
  if (colon == std::string::npos) return kLcmDefaultPort;
  try {
    return std::stoi(hostport.substr(colon + 1));
  } catch (const std::exception&) {
    return kLcmDefaultPort;
  }
}

UdpDrops::UdpDrops(std::vector<int> ports) : ports_(std::move(ports)), baseline_(0) {
  baseline_ = total();
}

std::int64_t UdpDrops::total() const {
  std::ifstream file("/proc/self/net/udp");
  std::stringstream text;
  text << file.rdbuf();
  std::int64_t sum = 0;
  for (const auto& socket : parseProcNetUdp(text.str())) {
    if (std::find(ports_.begin(), ports_.end(), socket.local_port) != ports_.end()) {
      sum += socket.drops;
    }
  }
  return sum;
}

std::int64_t UdpDrops::sinceStart() const { return total() - baseline_; }

}  // namespace navbench::node
