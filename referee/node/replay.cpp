#include "replay.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <ostream>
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
  if (event.datalen >= 0 &&
      node::decodeMessage(msg, event.data, static_cast<std::size_t>(event.datalen))) {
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

// What a replay counted, for its summary.
struct Tally {
  std::int64_t events = 0;          // log events read
  std::int64_t expected_start = 0;  // byte where the next event should start
  std::int64_t skipped_bytes = 0;   // garbage LCM skipped over
  std::int64_t replaced = 0;        // GAME_EVENT/REFEREE of the log, left out
  std::int64_t frames = 0;          // SIM_TRUTH frames decoded
  std::int64_t vision_frames = 0;   // VISION frames judged
  std::map<std::string, std::int64_t> by_type;
};

// Judges a log event by event, in log order, as the live node would have.
class ReplayLoop {
 public:
  ReplayLoop(const ReplayOptions& options, Judge& judge, node::BadInputReport& report,
             std::ostream& out)
      : options_(options), judge_(judge), report_(report), out_(out), writer_(options.out_path) {}

  void run(lcm::LogFile& log) {
    while (const lcm::LogEvent* event = log.readNextEvent()) {
      // LCM skips to the next sync word over garbage; count what it skipped.
      const std::int64_t end = std::ftell(log.getFilePtr());
      const std::int64_t start = end - eventBytes(*event);
      if (start > tally_.expected_start) tally_.skipped_bytes += start - tally_.expected_start;
      tally_.expected_start = end;
      ++tally_.events;
      handle(*event);
    }
    out_.flush();
  }

  const Tally& tally() const { return tally_; }

 private:
  void handle(const lcm::LogEvent& event) {
    const std::string& channel = event.channel;
    // A log recorded with a live referee already has its events: this run's replace them.
    if (channel == node::kChannelGameEvent || channel == node::kChannelReferee) {
      ++tally_.replaced;
      return;
    }
    writer_.copy(event);
    if (channel == node::kChannelTruth) {
      nbmsg::sim_truth_t truth;
      if (!decode(event, truth, report_, tally_.events)) return;
      ++tally_.frames;
      emit(judge_.onTruth(truth), event.timestamp);
      // REFEREE follows every frame, as the live node publishes it before its SYNC
      if (!options_.vision_tick) {
        writer_.insert(node::kChannelReferee, judge_.state(truth.utime), event.timestamp);
      }
    } else if (channel == node::kChannelVision && judge_.input() == Input::kVision) {
      nbmsg::vision_frame_t vision;
      if (!decode(event, vision, report_, tally_.events)) return;
      ++tally_.vision_frames;
      emit(judge_.onVision(vision), event.timestamp);
      if (options_.vision_tick) {
        writer_.insert(node::kChannelReferee, judge_.state(vision.utime), event.timestamp);
      }
    } else if (channel == node::kChannelRefereeCommand) {
      nbmsg::referee_command_t command;
      if (!decode(event, command, report_, tally_.events)) return;
      judge_.onCommand(command);
    }
  }

  void emit(const std::vector<JudgedEvent>& events, std::int64_t timestamp) {
    for (const JudgedEvent& judged : events) {
      if (options_.json_lines) {
        out_ << toJson(judged.message) << '\n';
      } else {
        out_ << referee::describe(judged.event) << '\n';
      }
      ++tally_.by_type[referee::gameEventTypeName(judged.event.type)];
      writer_.insert(node::kChannelGameEvent, judged.message, timestamp);
    }
  }

  const ReplayOptions& options_;
  Judge& judge_;
  node::BadInputReport& report_;
  std::ostream& out_;
  Writer writer_;
  Tally tally_;
};

// The log's size in bytes, or -1 after one error line on `err` (missing or empty).
std::int64_t logSize(const std::string& path, std::ostream& err) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    err << kProgram << ": error: " << path << ": no such log" << std::endl;
    return -1;
  }
  if (info.st_size == 0) {
    err << kProgram << ": error: " << path << ": the log is empty" << std::endl;
    return -1;
  }
  return info.st_size;
}

void warnAboutDamage(const ReplayOptions& options, const Judge& judge, std::int64_t size,
                     const Tally& tally, std::ostream& err) {
  const std::string& path = options.log_path;
  if (tally.skipped_bytes > 0) {
    err << kProgram << ": warning: " << path << ": skipped " << tally.skipped_bytes
        << " bytes that are not LCM events (corrupt log?); judged the events around them"
        << std::endl;
  }
  if (tally.expected_start < size) {
    err << kProgram << ": warning: " << path
        << ": the log ends in the middle of an event: " << (size - tally.expected_start)
        << " trailing bytes after event " << tally.events << " of " << size
        << " bytes (truncated log?); the events up to the cut were judged" << std::endl;
  }
  if (tally.frames == 0 && judge.input() == Input::kTruth) {
    err << kProgram << ": warning: " << path
        << ": no SIM_TRUTH in the log (a converted SSL log or a run on an external simulator?): "
           "nothing to judge from truth; --input vision --tick vision judges its VISION"
        << std::endl;
  } else if (tally.frames == 0 && !options.vision_tick && !options.out_path.empty()) {
    err << kProgram << ": warning: " << path
        << ": no SIM_TRUTH in the log: its VISION was judged, but REFEREE states follow SIM_TRUTH "
           "frames, so --out has none; --tick vision writes one after every VISION frame"
        << std::endl;
  }
}

void summarise(const Tally& tally, const Judge& judge, const node::BadInputReport& report,
               std::ostream& err) {
  err << kProgram << ": replayed " << tally.events << " log events, " << tally.frames
      << " SIM_TRUTH frames, " << tally.vision_frames << " VISION frames, " << judge.framesJudged()
      << " frames judged from " << inputName(judge.input()) << ", " << judge.eventsFound()
      << " events";
  for (const auto& [type, count] : tally.by_type) err << ", " << type << " " << count;
  if (tally.replaced > 0) {
    err << "; replaced " << tally.replaced << " GAME_EVENT/REFEREE events of the log";
  }
  err << ", " << report.total() << " rejected inputs\n" << report.summary();
  err.flush();
}

}  // namespace

int runReplay(const ReplayOptions& options, Judge& judge, node::BadInputReport& report,
              std::ostream& out, std::ostream& err) {
  const std::string& path = options.log_path;
  const std::int64_t size = logSize(path, err);
  if (size < 0) return 1;
  lcm::LogFile log(path, "r");
  if (!log.good()) {
    err << kProgram << ": error: cannot open the log " << path << std::endl;
    return 1;
  }
  ReplayLoop loop(options, judge, report, out);
  loop.run(log);
  const Tally& tally = loop.tally();
  if (tally.events == 0) {
    err << kProgram << ": error: " << path << ": no LCM event could be read (not an LCM log?)"
        << std::endl;
    return 1;
  }
  warnAboutDamage(options, judge, size, tally, err);
  summarise(tally, judge, report, err);
  return 0;
}

}  // namespace navbench::referee_node
