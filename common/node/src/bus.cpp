#include "navbench/node/bus.hpp"

namespace navbench::node {

Bus::Bus(const std::string& program, const std::string& url)
    : program_(program), lcm_(url), report_(program) {
  if (!lcm_.good()) {
    throw std::runtime_error("cannot open the LCM bus" +
                             (url.empty() ? std::string(" (default URL)") : " at " + url));
  }
}

int Bus::handleFor(int timeout_ms) {
  const int status = lcm_.handleTimeout(timeout_ms);
  if (status < 0) throw std::runtime_error("LCM handle failed");
  return status;
}

}  // namespace navbench::node
