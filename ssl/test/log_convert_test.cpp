// navbench-ssl-log's two directions without a bus: a run log written here goes to an SSL
// log and back, and must give the same vision frames (positions to float precision of mm,
// times exactly) and the referee's state changes.

#include "log_convert.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <vector>

#include "lcm_convert.hpp"
#include "navbench/node/bus.hpp"
#include "navbench/node/lockstep.hpp"
#include "navbench/ssl/log_file.hpp"

namespace {

using namespace navbench;
using namespace navbench::ssl;

template <class Msg>
void put(lcm::LogFile& log, const char* channel, const Msg& msg, std::int64_t utime) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  lcm::LogEvent e{};
  e.timestamp = utime;
  e.channel = channel;
  e.datalen = static_cast<std::int32_t>(bytes.size());
  e.data = bytes.data();
  ASSERT_EQ(log.writeEvent(&e), 0);
}

VisionFrame frameAt(int k) {
  VisionFrame f;
  f.frame_number = k;
  f.sent_utime = 1000000 + k * 16667;
  f.capture_utime = f.sent_utime - 35000;
  f.robots.push_back({Team::kBlue, 0, Vec2(0.001 * k - 2.0, 0.5), 0.01 * k, 1.0});
  f.robots.push_back({Team::kYellow, 3, Vec2(1.25, -0.75 + 0.002 * k), -1.0, 1.0});
  f.balls.push_back({Vec2(0.1 * k, 0.0), 0.0, 1.0});
  return f;
}

class LogConvert : public ::testing::Test {
 protected:
  std::string path(const std::string& name) {
    const std::string p = ::testing::TempDir() + "ssl_conv_" + std::to_string(getpid()) + name;
    made_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const auto& p : made_) std::remove(p.c_str());
  }

  std::string runLog(int frames) {
    const std::string p = path("run.lcmlog");
    lcm::LogFile log(p, "w");
    for (int k = 0; k < frames; ++k) {
      const VisionFrame f = frameAt(k);
      put(log, node::kChannelVision, lcm_convert::visionMessage(f), f.sent_utime);
      put(log, "SIM_TRUTH", nbmsg::vision_frame_t{}, f.sent_utime);  // not converted
      nbmsg::referee_state_t state{};
      state.utime = f.sent_utime;
      state.game_state = k < 10 ? nbmsg::referee_state_t::GAME_HALT
                                : (k < 20 ? nbmsg::referee_state_t::GAME_STOP
                                          : nbmsg::referee_state_t::GAME_RUNNING);
      put(log, node::kChannelReferee, state, f.sent_utime);
    }
    return p;
  }

 private:
  std::vector<std::string> made_;
};

TEST_F(LogConvert, ToSslAndBackGivesTheSameFrames) {
  const std::string run = runLog(60);
  const std::string ssl = path("game.log.gz");
  node::BadInputReport report("test");
  LogConvertConfig config;
  const auto to_ssl = convert::toSsl(run, ssl, config, false, report);
  EXPECT_EQ(to_ssl.written.at("detection"), 60);
  EXPECT_EQ(to_ssl.written.at("geometry"), 1);  // 1 s of sim time: geometry once
  EXPECT_GE(to_ssl.written.at("referee"), 3);   // each change, and every 0.1 s
  EXPECT_EQ(report.total(), 0) << report.summary();
  // Records written by navbench carry sim time: read them back with the absolute origin.
  config.time.origin = TimeOrigin::kAbsolute;
  const std::string back = path("back.lcmlog");
  const auto to_lcm = convert::toLcm(ssl, back, config, report);
  EXPECT_TRUE(to_lcm.warning.empty()) << to_lcm.warning;
  EXPECT_EQ(to_lcm.written.at("VISION"), 60);
  EXPECT_EQ(to_lcm.written.at("REFEREE_COMMAND"), 3);  // HALT, STOP, START
  lcm::LogFile log(back, "r");
  int k = 0;
  std::vector<std::int8_t> commands;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel == "REFEREE_COMMAND") {
      nbmsg::referee_command_t c;
      ASSERT_TRUE(node::decodeMessage(c, e->data, static_cast<std::size_t>(e->datalen)));
      commands.push_back(c.command);
      continue;
    }
    ASSERT_EQ(e->channel, "VISION");
    nbmsg::vision_frame_t msg;
    ASSERT_TRUE(node::decodeMessage(msg, e->data, static_cast<std::size_t>(e->datalen)));
    const VisionFrame want = frameAt(k);
    const VisionFrame got = lcm_convert::visionFrame(msg);
    EXPECT_EQ(got.frame_number, k);
    EXPECT_EQ(got.sent_utime, want.sent_utime);
    EXPECT_EQ(got.capture_utime, want.capture_utime);
    ASSERT_EQ(got.robots.size(), 2U);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(got.robots[i].team, want.robots[i].team);
      EXPECT_EQ(got.robots[i].id, want.robots[i].id);
      EXPECT_NEAR(got.robots[i].position_m.x(), want.robots[i].position_m.x(), 1e-6);
      EXPECT_NEAR(got.robots[i].position_m.y(), want.robots[i].position_m.y(), 1e-6);
      EXPECT_NEAR(got.robots[i].theta_rad, want.robots[i].theta_rad, 1e-6);
    }
    ASSERT_EQ(got.balls.size(), 1U);
    EXPECT_NEAR(got.balls[0].position_m.x(), want.balls[0].position_m.x(), 1e-6);
    ++k;
  }
  EXPECT_EQ(k, 60);
  EXPECT_EQ(commands, (std::vector<std::int8_t>{nbmsg::referee_command_t::COMMAND_HALT,
                                                nbmsg::referee_command_t::COMMAND_STOP,
                                                nbmsg::referee_command_t::COMMAND_START}));
}

TEST_F(LogConvert, ATruncatedSslLogGivesItsFramesAndOneWarning) {
  const std::string ssl = path("game.log");
  node::BadInputReport report("test");
  LogConvertConfig config;
  convert::toSsl(runLog(30), ssl, config, true, report);
  std::string bytes;
  {
    std::ifstream in(ssl, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(ssl, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  const auto outcome = convert::toLcm(ssl, path("half.lcmlog"), config, report);
  EXPECT_FALSE(outcome.warning.empty());
  EXPECT_GT(outcome.written.at("VISION"), 5);
  EXPECT_LT(outcome.written.at("VISION"), 30);
}

}  // namespace
