// navbench-fuzz-seeds OUT_DIR: the seed corpora of the decoder fuzz targets, one folder per
// target (OUT_DIR/sim, planner, referee, coach), one file per channel: the channel byte and
// then the sample of that channel's type from test/lcm_samples.hpp (every field set, so
// every decoder branch is reachable from a seed), and for most types a second file with a
// message a real run sends. The referee's come in truth and in vision mode.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "fuzz_bus.hpp"
#include "lcm_samples.hpp"
#include "nbmsg/nav_telemetry_batch_t.hpp"
#include "nbmsg/referee_command_t.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/sync_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "nbmsg/team_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace fs = std::filesystem;
namespace fz = navbench::fuzz;

namespace {

template <class Msg>
std::vector<std::uint8_t> encode(const Msg& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// A message a real run sends, per type, so the first mutations start past the checks that
// the counter-rule samples fail (their team values are no team): two robots about to
// collide, the game running, a planner's telemetry batch.
std::map<std::string, std::vector<std::uint8_t>> plausibleSamples() {
  std::map<std::string, std::vector<std::uint8_t>> out;
  nbmsg::sim_truth_t truth{};
  truth.utime = 1'000'000;
  truth.frame_number = 60;
  truth.robots.resize(2);
  truth.robots[0].team = nbmsg::team_t::BLUE;
  truth.robots[0].vx = 2.0;
  truth.robots[1].team = nbmsg::team_t::YELLOW;
  truth.robots[1].id = 1;
  truth.robots[1].x = 0.17;
  truth.num_robots = 2;
  out["sim_truth_t"] = encode(truth);
  nbmsg::vision_frame_t vision{};
  vision.utime = vision.capture_utime = 1'000'000;
  vision.frame_number = vision.sim_frame = 60;
  vision.robots.resize(2);
  vision.robots[0].team = nbmsg::team_t::BLUE;
  vision.robots[0].confidence = 0.9F;
  vision.robots[1].team = nbmsg::team_t::YELLOW;
  vision.robots[1].id = 1;
  vision.robots[1].x = 0.17;
  vision.robots[1].confidence = 0.9F;
  vision.num_robots = 2;
  vision.balls.resize(1);
  vision.balls[0].confidence = 0.9F;
  vision.num_balls = 1;
  out["vision_frame_t"] = encode(vision);
  nbmsg::team_commands_t commands{};
  commands.utime = 1'000'000;
  commands.team = nbmsg::team_t::BLUE;
  commands.commands.resize(1);
  commands.commands[0].vx = 1.0;
  commands.num_commands = 1;
  out["team_commands_t"] = encode(commands);
  nbmsg::sync_t sync{};
  sync.utime = 1'000'000;
  sync.frame_number = 60;
  sync.participant = "planner-blue";
  out["sync_t"] = encode(sync);
  nbmsg::referee_command_t command{};
  command.utime = 500'000;
  command.command = nbmsg::referee_command_t::COMMAND_START;
  out["referee_command_t"] = encode(command);
  nbmsg::referee_state_t state{};
  state.utime = 500'000;
  state.game_state = nbmsg::referee_state_t::GAME_RUNNING;
  out["referee_state_t"] = encode(state);
  nbmsg::nav_telemetry_t telemetry{};
  telemetry.utime = 1'000'000;
  telemetry.team = nbmsg::team_t::BLUE;
  telemetry.task_id = 1;
  telemetry.state = nbmsg::nav_telemetry_t::STATE_PATH_EXECUTION;
  telemetry.strategy = "tbbes";
  telemetry.goal_x = 1.0;
  telemetry.samples.resize(2);
  telemetry.num_samples = 2;
  telemetry.obstacles.resize(1);
  telemetry.obstacles[0].kind = nbmsg::nav_obstacle_t::KIND_MOVING;
  telemetry.obstacles[0].radius = 0.18;
  telemetry.num_obstacles = 1;
  out["nav_telemetry_t"] = encode(telemetry);
  nbmsg::nav_telemetry_batch_t batch{};
  batch.utime = telemetry.utime;
  batch.team = telemetry.team;
  batch.robots = {telemetry, telemetry};
  batch.robots[1].robot_id = 1;
  batch.num_robots = 2;
  out["nav_telemetry_batch_t"] = encode(batch);
  return out;
}

void writeSeed(const fs::path& dir, const std::string& name, unsigned char first,
               const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(dir / name, std::ios::binary);
  out.put(static_cast<char>(first));
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

int writeTarget(const fs::path& root, const std::string& target,
                const std::vector<fz::FuzzChannel>& channels, int modes,
                const std::map<std::string, std::vector<std::uint8_t>>& samples) {
  static const auto plausible = plausibleSamples();
  const fs::path dir = root / target;
  fs::create_directories(dir);
  int written = 0;
  for (int mode = 0; mode < modes; ++mode) {
    for (std::size_t i = 0; i < channels.size(); ++i) {
      const auto it = samples.find(channels[i].type_name);
      if (it == samples.end()) {
        std::cerr << "navbench-fuzz-seeds: no sample of " << channels[i].type_name << "\n";
        return -1;
      }
      const auto first =
          static_cast<unsigned char>(static_cast<std::size_t>(mode) * channels.size() + i);
      const std::string name = std::to_string(first) + "-" + channels[i].channel;
      writeSeed(dir, name, first, it->second);
      ++written;
      const auto real = plausible.find(channels[i].type_name);
      if (real != plausible.end()) {
        writeSeed(dir, name + "-plausible", first, real->second);
        ++written;
      }
    }
  }
  return written;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: navbench-fuzz-seeds OUT_DIR\n";
    return 1;
  }
  std::map<std::string, std::vector<std::uint8_t>> samples;
  for (auto& sample : navbench::test::allSamples()) samples[sample.type_name] = sample.bytes;
  const fs::path root(argv[1]);
  const int counts[] = {writeTarget(root, "sim", fz::simChannels(), 1, samples),
                        writeTarget(root, "planner", fz::plannerChannels(), 1, samples),
                        writeTarget(root, "referee", fz::refereeChannels(), 2, samples),
                        writeTarget(root, "coach", fz::coachChannels(), 1, samples)};
  for (int n : counts) {
    if (n < 0) return 1;
  }
  std::cout << "seeds in " << root.string() << ": sim " << counts[0] << ", planner " << counts[1]
            << ", referee " << counts[2] << ", coach " << counts[3] << "\n";
  return 0;
}
