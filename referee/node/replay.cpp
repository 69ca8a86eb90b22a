#include "replay.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <map>
#include <memory>
#include <ostream>
#include <sys/stat.h>
#include <vector>

#include "navbench/node/lockstep.hpp"

namespace navbench::referee_node {

namespace {

constexpr const char* kProgram = "navbench-referee";

// Bytes of one event in an LCM log: sync word, event number, timestamp, channel length,
// payload length, then the channel and the payload.
std::int64_t eventBytes(const lcm::LogEvent& event) {
  return 4 + 8 + 8 + 4 + 4 + static_cast<std::int64_t>(event.channel.size()) + event.datalen;
}

template <class Msg>
bool decode(const lcm::LogEvent& event, Msg& msg, node::BadInputReport& report,
            std::int64_t index) {
  if (event.datalen >= 0 && node::decodeMessage(msg, event.data,
                                                static_cast<std::size_t>(event.datalen))) {
    return true;
  }
  report.reject("undecodable:" + event.channel,
                "log event " + std::to_string(index) + ": " + std::to_string(event.datalen) +
                    " bytes on " + event.channel + " are not a valid " + Msg::getTypeName() +
                    " (wrong type, fingerprint or length)");
  return false;
}

class Writer {
 public:
  explicit Writer(const std::string& path) {
    if (!path.empty()) log_ = std::make_unique<lcm::LogFile>(path, "w");
    if (log_ && !log_->good()) throw std::runtime_error("cannot write the log " + path);
  }
  bool on() const { return log_ != nullptr; }

  void copy(const lcm::LogEvent& event) {
    if (!log_) return;
    lcm::LogEvent copy = event;
    write(copy);
  }

  template <class Msg>
  void insert(const std::string& channel, const Msg& msg, std::int64_t timestamp) {
    if (!log_) return;
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    lcm::LogEvent event;
    event.eventnum = 0;  // the writer numbers events itself
    event.timestamp = timestamp;
    event.channel = channel;
    event.datalen = static_cast<std::int32_t>(bytes.size());
    event.data = bytes.data();
    write(event);
  }

 private:
  void write(lcm::LogEvent& event) {
    if (log_->writeEvent(&event) != 0) throw std::runtime_error("writing the output log failed");
  }
  std::unique_ptr<lcm::LogFile> log_;
};

}  // namespace

int runReplay(const ReplayOptions& options, Judge& judge, node::BadInputReport& report,
              std::ostream& out, std::ostream& err) {
  const std::string& path = options.log_path;
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    err << kProgram << ": error: " << path << ": no such log" << std::endl;
    return 1;
  }
  const std::int64_t size = info.st_size;
  if (size == 0) {
    err << kProgram << ": error: " << path << ": the log is empty" << std::endl;
    return 1;
  }
  lcm::LogFile log(path, "r");
  if (!log.good()) {
    err << kProgram << ": error: cannot open the log " << path << std::endl;
    return 1;
  }
  Writer writer(options.out_path);
  const std::string truth_channel = node::kChannelTruth;
  const std::string vision_channel = node::kChannelVision;
  const std::string command_channel = node::kChannelRefereeCommand;
  const std::string event_channel = node::kChannelGameEvent;
  const std::string state_channel = node::kChannelReferee;

  std::int64_t index = 0;
  std::int64_t expected_start = 0;
  std::int64_t skipped_bytes = 0;
  std::int64_t replaced = 0;
  std::int64_t frames = 0;
  std::map<std::string, std::int64_t> by_type;
  auto emit = [&](const std::vector<JudgedEvent>& events, std::int64_t timestamp) {
    for (const JudgedEvent& judged : events) {
      if (options.json_lines) {
        out << toJson(judged.message) << '\n';
      } else {
        out << referee::describe(judged.event) << '\n';
      }
      ++by_type[referee::gameEventTypeName(judged.event.type)];
      writer.insert(event_channel, judged.message, timestamp);
    }
  };

  while (const lcm::LogEvent* event = log.readNextEvent()) {
    // LCM skips to the next sync word over garbage; count what it skipped.
    const std::int64_t end = std::ftell(log.getFilePtr());
    const std::int64_t start = end - eventBytes(*event);
    if (start > expected_start) skipped_bytes += start - expected_start;
    expected_start = end;
    ++index;
    const std::string& channel = event->channel;
    // A log recorded with a live referee already has its events: this run's replace them.
    if (channel == event_channel || channel == state_channel) {
      ++replaced;
      continue;
    }
    writer.copy(*event);
    if (channel == truth_channel) {
      nbmsg::sim_truth_t truth;
      if (!decode(*event, truth, report, index)) continue;
      ++frames;
      emit(judge.onTruth(truth), event->timestamp);
      // REFEREE follows every frame, as the live node publishes it before its SYNC
      writer.insert(state_channel, judge.state(truth.utime), event->timestamp);
    } else if (channel == vision_channel && judge.input() == Input::kVision) {
      nbmsg::vision_frame_t vision;
      if (!decode(*event, vision, report, index)) continue;
      emit(judge.onVision(vision), event->timestamp);
    } else if (channel == command_channel) {
      nbmsg::referee_command_t command;
      if (!decode(*event, command, report, index)) continue;
      judge.onCommand(command);
    }
  }
  out.flush();

  if (index == 0) {
    err << kProgram << ": error: " << path << ": no LCM event could be read (not an LCM log?)"
        << std::endl;
    return 1;
  }
  if (skipped_bytes > 0) {
    err << kProgram << ": warning: " << path << ": skipped " << skipped_bytes
        << " bytes that are not LCM events (corrupt log?); judged the events around them"
        << std::endl;
  }
  if (expected_start < size) {
    err << kProgram << ": warning: " << path << ": the log ends in the middle of an event: "
        << (size - expected_start) << " trailing bytes after event " << index << " of "
        << size << " bytes (truncated log?); the events up to the cut were judged" << std::endl;
  }
  if (frames == 0) {
    err << kProgram << ": warning: " << path << ": no SIM_TRUTH frame in the log" << std::endl;
  }
  err << kProgram << ": replayed " << index << " log events, " << frames << " SIM_TRUTH frames, "
      << judge.framesJudged() << " frames judged from " << inputName(judge.input()) << ", "
      << judge.eventsFound() << " events";
  for (const auto& [type, count] : by_type) err << ", " << type << " " << count;
  if (replaced > 0) err << "; replaced " << replaced << " GAME_EVENT/REFEREE events of the log";
  err << ", " << report.total() << " rejected inputs\n" << report.summary();
  err.flush();
  return 0;
}

}  // namespace navbench::referee_node
