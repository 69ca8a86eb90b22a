#include <deque>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>

#include "lcm_convert.hpp"
#include "log_convert.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/node/validate.hpp"
#include "navbench/ssl/log_file.hpp"
#include "navbench/ssl/referee.hpp"
#include "navbench/ssl/vision_out.hpp"

namespace navbench::ssl::convert {

namespace {

// A game controller lists the events since play last continued; a long run of fouls while
// running would make every Referee message grow, so only the latest ones are kept.
constexpr std::size_t kMaxGameEvents = 32;

bool sameState(const RefereeSnapshot& a, const RefereeSnapshot& b) {
  auto same = [](const RefereeSnapshot::Tally& x, const RefereeSnapshot::Tally& y) {
    return x.fouls == y.fouls && x.yellow_cards == y.yellow_cards && x.red_cards == y.red_cards;
  };
  return a.state == b.state && a.command_counter == b.command_counter && same(a.blue, b.blue) &&
         same(a.yellow, b.yellow);
}

class ToSsl {
 public:
  ToSsl(const std::string& out, const LogConvertConfig& config, node::BadInputReport& report)
      : config_(config),
        report_(report),
        writer_(out),
        encoder_(config.detection, config.field()),
        geometry_(geometryPacket(config.field()).SerializeAsString()),
        settings_{config.blue_name, config.yellow_name, config.epoch_s} {}

  void event(const lcm::LogEvent& e) {
    if (e.channel == node::kChannelVision) {
      vision(e);
    } else if (e.channel == node::kChannelReferee) {
      referee(e);
    } else if (e.channel == node::kChannelGameEvent) {
      gameEvent(e);
    }
  }

  Outcome finish(bool index) {
    if (index && !writer_.writeIndex()) throw std::runtime_error(writer_.error());
    if (!writer_.close()) throw std::runtime_error(writer_.error());
    return outcome_;
  }

 private:
  template <class Msg>
  bool decode(const lcm::LogEvent& e, Msg& msg) {
    if (node::decodeMessage(msg, e.data, static_cast<std::size_t>(e.datalen))) return true;
    report_.reject("undecodable:" + e.channel, std::to_string(e.datalen) + " bytes on " +
                                                   e.channel + " (event " +
                                                   std::to_string(e.eventnum) + ")");
    return false;
  }

  void write(std::int64_t utime, std::int32_t type, std::string payload, const char* kind) {
    SslLogRecord record{(utime + secondsToUtime(config_.epoch_s)) * 1000, type, std::move(payload)};
    if (!writer_.write(record)) throw std::runtime_error(writer_.error());
    ++outcome_.written[kind];
  }

  void vision(const lcm::LogEvent& e) {
    nbmsg::vision_frame_t msg;
    if (!decode(e, msg)) return;
    if (auto problem = node::checkVision(msg)) {
      report_.reject("vision:" + problem->kind, problem->detail);
      return;
    }
    if (!last_geometry_ ||
        msg.utime - *last_geometry_ >= secondsToUtime(config_.geometry_period_s)) {
      last_geometry_ = msg.utime;
      write(msg.utime, kLogVision2014, geometry_, "geometry");
    }
    const VisionFrame frame = lcm_convert::visionFrame(msg);
    // The unix clock of a converted log is sim time + epoch_s.
    const double now_s = config_.epoch_s + utimeToSeconds(frame.sent_utime);
    write(msg.utime, kLogVision2014, encoder_.detectionPacket(frame, now_s).SerializeAsString(),
          "detection");
  }

  void referee(const lcm::LogEvent& e) {
    nbmsg::referee_state_t msg;
    if (!decode(e, msg)) return;
    const auto state = lcm_convert::refereeSnapshot(msg);
    if (!state) {
      report_.reject("referee:unknown_state",
                     "REFEREE game_state " + std::to_string(static_cast<int>(msg.game_state)));
      return;
    }
    if (state->state == GameCommand::kStart && last_ && last_->state != GameCommand::kStart) {
      events_.clear();  // play continued: the game controller clears its list then
    }
    const bool due = !last_ || !sameState(*last_, *state) ||
                     state->utime - last_->utime >= secondsToUtime(config_.referee_period_s);
    if (!due) return;
    last_ = state;
    write(state->utime, kLogReferee2013,
          refereeMessage(*state, {events_.begin(), events_.end()}, settings_).SerializeAsString(),
          "referee");
  }

  void gameEvent(const lcm::LogEvent& e) {
    nbmsg::game_event_t msg;
    if (!decode(e, msg)) return;
    const auto foul = lcm_convert::foul(msg);
    if (!foul) {
      report_.reject("game_event:unknown_type",
                     "GAME_EVENT type " + std::to_string(static_cast<int>(msg.type)));
      return;
    }
    if (auto event = gameEventFor(*foul, config_.epoch_s)) {
      events_.push_back(*event);
      if (events_.size() > kMaxGameEvents) events_.pop_front();
      ++outcome_.written["game_events"];
    }
  }

  LogConvertConfig config_;
  node::BadInputReport& report_;
  SslLogWriter writer_;
  DetectionEncoder encoder_;
  std::string geometry_;
  RefereeMessageSettings settings_;
  std::optional<std::int64_t> last_geometry_;
  std::optional<RefereeSnapshot> last_;
  std::deque<sslproto::GameEvent> events_;
  Outcome outcome_;
};

}  // namespace

Outcome toSsl(const std::string& in, const std::string& out, const LogConvertConfig& config,
              bool index, node::BadInputReport& report) {
  lcm::LogFile log(in, "r");
  if (!log.good()) throw std::runtime_error("cannot read the LCM log " + in);
  ToSsl converter(out, config, report);
  while (const lcm::LogEvent* event = log.readNextEvent()) converter.event(*event);
  return converter.finish(index);
}

}  // namespace navbench::ssl::convert
