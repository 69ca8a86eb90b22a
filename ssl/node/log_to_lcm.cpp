#include <lcm/lcm-cpp.hpp>
#include <stdexcept>
#include <vector>

#include "lcm_convert.hpp"
#include "log_convert.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/ssl/decode.hpp"
#include "navbench/ssl/log_file.hpp"
#include "navbench/ssl/referee.hpp"
#include "navbench/ssl/vision_in.hpp"
#include "ssl_gc_referee_message.pb.h"
#include "ssl_vision_wrapper.pb.h"

namespace navbench::ssl::convert {

namespace {

class ToLcm {
 public:
  ToLcm(const std::string& out, const LogConvertConfig& config, node::BadInputReport& report)
      : config_(config),
        report_(report),
        log_(out, "w"),
        time_(config.time),
        merger_(config.merge) {
    if (!log_.good()) throw std::runtime_error("cannot create the LCM log " + out);
  }

  void record(const SslLogRecord& r) {
    const std::int64_t utime = time_.utimeAt(r.receive_time_ns / 1000);
    if (auto frame = merger_.flush(utime)) vision(*frame);
    switch (r.type) {
      case kLogVision2014:
        detection(r, utime);
        break;
      case kLogReferee2013:
        referee(r, utime);
        break;
      case kLogVision2010:
        skip("legacy_vision_2010", "the 2010 vision format is not read; use a 2014 log");
        break;
      case kLogTracker2020:
        skip("tracker_2020", "tracker packets are not converted (VISION is raw vision)");
        break;
      default:
        skip("type_" + std::to_string(r.type), "no navbench message for this record type");
    }
  }

  Outcome finish() {
    if (auto frame = merger_.flush(0, true)) vision(*frame);
    return outcome_;
  }

 private:
  void skip(const std::string& what, const std::string& why) {
    report_.reject("skipped:" + what, why);
  }

  template <class Msg>
  void put(const char* channel, const Msg& msg, std::int64_t utime, const char* kind) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    lcm::LogEvent event{};
    event.timestamp = utime;
    event.channel = channel;
    event.datalen = static_cast<std::int32_t>(bytes.size());
    event.data = bytes.data();
    if (log_.writeEvent(&event) != 0) throw std::runtime_error("cannot write the LCM log");
    ++outcome_.written[kind];
  }

  void vision(const VisionFrame& frame) {
    put(node::kChannelVision, lcm_convert::visionMessage(frame), frame.sent_utime, "VISION");
  }

  void detection(const SslLogRecord& r, std::int64_t utime) {
    sslproto::SSL_WrapperPacket packet;
    if (auto bad = decodeInto(packet, r.payload.data(), r.payload.size(), "vision",
                              Strictness::kLenient)) {
      report_.reject(bad->kind, bad->detail);
      return;
    }
    if (!packet.has_detection()) return;  // geometry: the field is the run's setting
    std::vector<Problem> problems;
    auto camera = readDetection(packet.detection(), utime, config_.time, problems);
    for (const Problem& p : problems) report_.reject(p.kind, p.detail);
    if (!camera) return;
    for (const VisionFrame& frame : merger_.add(std::move(*camera))) vision(frame);
  }

  void referee(const SslLogRecord& r, std::int64_t utime) {
    sslproto::Referee referee;
    if (auto bad = decodeInto(referee, r.payload.data(), r.payload.size(), "referee",
                              Strictness::kLenient)) {
      report_.reject(bad->kind, bad->detail);
      return;
    }
    if (auto command = follower_.update(referee)) {
      put(node::kChannelRefereeCommand, lcm_convert::refereeCommandMessage(*command, utime), utime,
          "REFEREE_COMMAND");
    }
  }

  LogConvertConfig config_;
  node::BadInputReport& report_;
  lcm::LogFile log_;
  TimeBase time_;
  CameraMerger merger_;
  RefereeFollower follower_;
  Outcome outcome_;
};

}  // namespace

Outcome toLcm(const std::string& in, const std::string& out, const LogConvertConfig& config,
              node::BadInputReport& report) {
  SslLogReader reader(in);
  if (!reader.ok()) throw std::runtime_error(reader.error());
  ToLcm converter(out, config, report);
  while (auto record = reader.next()) converter.record(*record);
  Outcome outcome = converter.finish();
  outcome.warning = reader.warning();
  return outcome;
}

}  // namespace navbench::ssl::convert
