#include "navbench/node/bus.hpp"

#include <cerrno>

namespace navbench::node {

Bus::Bus(const std::string& program, const std::string& url)
    : program_(program), lcm_(url), report_(program) {
  if (!lcm_.good()) {
    throw std::runtime_error("cannot open the LCM bus" +
                             (url.empty() ? std::string(" (default URL)") : " at " + url));
  }
}

int Bus::handleFor(int timeout_ms) {
  errno = 0;
  const int status = lcm_.handleTimeout(timeout_ms);
  if (status < 0) {
    // LCM waits in select(), which a signal interrupts (EINTR) whatever SA_RESTART says.
    // That is no bus failure: SIGINT/SIGTERM only set the stop flag (installStopSignals),
    // and every caller's loop checks stopRequested(). Throwing here made a stopped node
    // exit with "error: LCM handle failed" instead of stopping cleanly.
    if (errno == EINTR) return 0;
    throw std::runtime_error("LCM handle failed");
  }
  return status;
}

}  // namespace navbench::node
