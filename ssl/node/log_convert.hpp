#pragma once
// navbench-ssl-log: LCM run logs <-> SSL log files, streaming (docs/ssl_protocols.md,
// "Log files").

#include <cstdint>
#include <map>
#include <string>

#include "navbench/node/bad_input.hpp"
#include "navbench/ssl/config.hpp"

namespace navbench::ssl::convert {

struct Outcome {
  std::map<std::string, std::int64_t> written;  // records or events written, by kind
  std::string warning;                          // damage in the input, if any
};

/// RUN.lcmlog -> SSL log: VISION -> type 4 detections (+ geometry every geometry_period_s
/// of sim time), REFEREE -> type 3 Referee (on a change, else every referee_period_s), with
/// the GAME_EVENT fouls the league has events for. Throws std::runtime_error when a file
/// cannot be opened or written.
Outcome toSsl(const std::string& in, const std::string& out, const LogConvertConfig& config,
              bool index, node::BadInputReport& report);

/// SSL log -> LCM log: type 4 vision -> VISION (cameras merged), type 3 Referee ->
/// REFEREE_COMMAND; other types are counted and skipped. No SIM_TRUTH exists in such a log.
Outcome toLcm(const std::string& in, const std::string& out, const LogConvertConfig& config,
              node::BadInputReport& report);

}  // namespace navbench::ssl::convert
