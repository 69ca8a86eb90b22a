// decodeMessage: every malformed byte string is a `false`, never an exception.
#include <gtest/gtest.h>
#include <sys/time.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "navbench/node/bus.hpp"
#include "navbench/node/validate.hpp"
#include "nbmsg/sync_t.hpp"

namespace navbench::node {
namespace {

std::vector<std::uint8_t> encodedSync() {
  nbmsg::sync_t sync{};
  sync.utime = 1000;
  sync.frame_number = 3;
  sync.participant = "ab";
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(sync.getEncodedSize()));
  EXPECT_EQ(sync.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  return bytes;
}

// Bytes 24..27: the participant string's int32 length (fingerprint 8, utime 8, frame 8).
void setStringLength(std::vector<std::uint8_t>& bytes, std::int32_t length) {
  const auto u = static_cast<std::uint32_t>(length);
  bytes[24] = static_cast<std::uint8_t>(u >> 24);
  bytes[25] = static_cast<std::uint8_t>(u >> 16);
  bytes[26] = static_cast<std::uint8_t>(u >> 8);
  bytes[27] = static_cast<std::uint8_t>(u);
}

TEST(DecodeMessage, AcceptsAValidMessage) {
  const auto bytes = encodedSync();
  nbmsg::sync_t out;
  ASSERT_TRUE(decodeMessage(out, bytes.data(), bytes.size()));
  EXPECT_EQ(out.participant, "ab");
  EXPECT_EQ(out.frame_number, 3);
}

TEST(DecodeMessage, RejectsZeroAndNegativeStringLengthsWithoutThrowing) {
  // lcm-gen's decoder calls string::assign(p, len - 1), which throws for len <= 0; for
  // INT32_MIN, len - 1 overflows and it reads 2 GB past the buffer (SIGSEGV) unless the
  // string_lengths.hpp pre-check stops it first.
  for (std::int32_t length : {0, -1, -5, -100000, INT32_MIN, INT32_MIN + 1}) {
    auto bytes = encodedSync();
    setStringLength(bytes, length);
    nbmsg::sync_t out;
    EXPECT_FALSE(decodeMessage(out, bytes.data(), bytes.size())) << "length " << length;
  }
}

// The suspect of docs/reliability.md, byte for byte: a 31-byte SYNC whose participant
// length is INT32_MIN. Before the string_lengths.hpp pre-check it killed navbench-sim
// (SIGSEGV in the generated decoder); it must be a plain rejection.
TEST(DecodeMessage, Int32MinStringLengthIsRejected) {
  const std::vector<std::uint8_t> bytes = {
      0xf1, 0xc2, 0xc3, 0xa4, 0x6a, 0xdd, 0x07, 0xf3,  // sync_t fingerprint
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x03, 0xe8,  // utime 1000
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x03,  // frame_number 3
      0x80, 0x00, 0x00, 0x00,                          // participant length INT32_MIN
      0x61, 0x62, 0x00};                               // "ab\0"
  auto expected = encodedSync();
  setStringLength(expected, INT32_MIN);
  ASSERT_EQ(bytes, expected) << "sync_t's layout or fingerprint changed";
  nbmsg::sync_t out;
  EXPECT_FALSE(decodeMessage(out, bytes.data(), bytes.size()));
}

// What navbench-fuzz-sim found in its first seconds with the pre-check switched off (the
// reproducer minus its channel byte, SIM_CONTROL): a mutated sim_control_t whose realism
// length (bytes 25..28) is INT32_MIN. UBSan: "signed integer overflow: -2147483648 - 1" in
// sim_control_t::_decodeNoHash; without sanitizers, SIGSEGV in navbench-sim.
TEST(DecodeMessage, TheFuzzersSimControlReproducerIsRejected) {
  const std::vector<std::uint8_t> bytes = {
      0xd4, 0x3c, 0xd8, 0x36, 0x27, 0xb0, 0xa2, 0x39, 0x00, 0x5d, 0x00, 0x00, 0x00, 0x3b, 0x9a,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x32, 0xc2, 0x9a, 0x59, 0x80, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x40, 0x33, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x60, 0x34, 0x80, 0x00, 0x00, 0x00,
      0x31, 0x80, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x40, 0x32, 0x80, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x40, 0x33, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x34, 0x80, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x40, 0x31, 0x80, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x40, 0x32,
      0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x33, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,
      0x34, 0x80, 0x00, 0x00, 0x00, 0x31, 0x80, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x40, 0x32,
      0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x33, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,
      0x34, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  ASSERT_EQ(bytes.size(), 146U);
  EXPECT_TRUE(hasBadStringLength<nbmsg::sim_control_t>(bytes.data(), bytes.size()));
  nbmsg::sim_control_t out;
  EXPECT_FALSE(decodeMessage(out, bytes.data(), bytes.size()));
}

template <class Msg>
std::vector<std::uint8_t> encoded(const Msg& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  EXPECT_EQ(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  return bytes;
}

// For every string of `msg` (each given by its distinct content): the intact message
// decodes, and the same bytes with that string's length set to each hostile value do not.
// The length field is found from the content, not from the layout in string_lengths.hpp,
// so a stale layout there fails here (on INT32_MIN, as a crash).
template <class Msg>
void expectEveryStringLengthGuarded(const Msg& msg, const std::vector<std::string>& contents) {
  const auto bytes = encoded(msg);
  Msg out;
  ASSERT_TRUE(decodeMessage(out, bytes.data(), bytes.size())) << Msg::getTypeName();
  for (const std::string& content : contents) {
    const std::string needle = content + '\0';
    const auto at = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
    ASSERT_NE(at, bytes.end()) << content;
    const auto length_at = static_cast<std::size_t>(at - bytes.begin()) - 4;
    for (std::int32_t length : {INT32_MIN, INT32_MIN + 1, -1, 0}) {
      auto bad = bytes;
      const auto u = static_cast<std::uint32_t>(length);
      for (int i = 0; i < 4; ++i) {
        bad[length_at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (24 - 8 * i));
      }
      EXPECT_TRUE(hasBadStringLength<Msg>(bad.data(), bad.size()))
          << Msg::getTypeName() << " string '" << content << "' length " << length;
      EXPECT_FALSE(decodeMessage(out, bad.data(), bad.size()))
          << Msg::getTypeName() << " string '" << content << "' length " << length;
    }
  }
}

TEST(StringLengths, GuardsEveryStringOfEveryTypeThatHasOne) {
  nbmsg::sync_t sync{};
  sync.participant = "planner-blue";
  expectEveryStringLengthGuarded(sync, {"planner-blue"});

  nbmsg::process_status_t status{};
  status.participant = "sim#";
  status.version = "v#";
  status.config_hash = "hash#";
  status.detail = "detail#";
  status.counter_names = {"first#", "second#"};
  status.counter_values = {1, 2};
  status.num_counters = 2;
  expectEveryStringLengthGuarded(status, {"sim#", "v#", "hash#", "detail#", "first#", "second#"});

  nbmsg::nav_telemetry_t telemetry{};
  telemetry.strategy = "tbbes#";
  telemetry.samples.resize(2);
  telemetry.num_samples = 2;
  telemetry.obstacles.resize(3);
  telemetry.num_obstacles = 3;
  expectEveryStringLengthGuarded(telemetry, {"tbbes#"});

  // A batch: each robot's strategy string sits behind the previous robot's samples and
  // obstacles, so the walk must step over both.
  nbmsg::nav_telemetry_batch_t batch{};
  batch.robots = {telemetry, telemetry, telemetry};
  batch.robots[1].strategy = "vg#";
  batch.robots[1].obstacles.resize(1);
  batch.robots[1].num_obstacles = 1;
  batch.robots[2].strategy = "ompl#";
  batch.robots[2].samples.clear();
  batch.robots[2].num_samples = 0;
  batch.num_robots = 3;
  expectEveryStringLengthGuarded(batch, {"tbbes#", "vg#", "ompl#"});

  nbmsg::sim_control_t control{};
  control.realism = "realistic#";
  control.placements.resize(1);
  control.num_placements = 1;
  expectEveryStringLengthGuarded(control, {"realistic#"});

  nbmsg::task_event_t event{};
  event.scenario = "scene#";
  event.detail = "why#";
  expectEveryStringLengthGuarded(event, {"scene#", "why#"});
}

TEST(StringLengths, LayoutsArePinnedToTheFingerprintsTheyWereWrittenFor) {
  // A failure here means a type with strings changed: update its walk in
  // string_lengths.hpp from lcmtypes/*.lcm, then its kHash.
  EXPECT_EQ(nbmsg::sync_t::getHash(), StringLengths<nbmsg::sync_t>::kHash);
  EXPECT_EQ(nbmsg::process_status_t::getHash(), StringLengths<nbmsg::process_status_t>::kHash);
  EXPECT_EQ(nbmsg::nav_telemetry_t::getHash(), StringLengths<nbmsg::nav_telemetry_t>::kHash);
  EXPECT_EQ(nbmsg::nav_telemetry_batch_t::getHash(),
            StringLengths<nbmsg::nav_telemetry_batch_t>::kHash);
  EXPECT_EQ(nbmsg::sim_control_t::getHash(), StringLengths<nbmsg::sim_control_t>::kHash);
  EXPECT_EQ(nbmsg::task_event_t::getHash(), StringLengths<nbmsg::task_event_t>::kHash);
  // and the types without strings really have none (the default specialisation)
  EXPECT_FALSE(StringLengths<nbmsg::sim_truth_t>::kHasStrings);
  EXPECT_FALSE(StringLengths<nbmsg::vision_frame_t>::kHasStrings);
}

TEST(DecodeMessage, RejectsTruncatedAndWrongFingerprint) {
  auto bytes = encodedSync();
  nbmsg::sync_t out;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_FALSE(decodeMessage(out, bytes.data(), n)) << n << " bytes";
  }
  bytes[0] ^= 0x01;
  EXPECT_FALSE(decodeMessage(out, bytes.data(), bytes.size()));
}

// A signal while Bus waits (SIGTERM to a node; libFuzzer's timer in test/fuzz) interrupts
// LCM's select() with EINTR. That must read as "nothing handled" so the caller's loop sees
// the stop flag; it used to throw, and navbench-sim answered SIGTERM with "error: LCM
// handle failed" (exit 1) instead of its clean stop.
volatile std::sig_atomic_t g_alarms = 0;

TEST(BusHandleFor, ASignalDuringTheWaitIsNotABusFailure) {
  struct sigaction action {};
  action.sa_handler = [](int) { g_alarms = g_alarms + 1; };
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  ASSERT_EQ(sigaction(SIGALRM, &action, &previous), 0);
  Bus bus("decode_test", "memq://");
  itimerval once{};
  once.it_value.tv_usec = 20000;  // well inside the wait below
  ASSERT_EQ(setitimer(ITIMER_REAL, &once, nullptr), 0);
  int handled = -1;
  EXPECT_NO_THROW(handled = bus.handleFor(5000));
  sigaction(SIGALRM, &previous, nullptr);
  EXPECT_EQ(g_alarms, 1);
  EXPECT_EQ(handled, 0);
}

nbmsg::sim_truth_t oneRobotTruth() {
  // {} zeroes every field: lcm-gen's structs leave doubles uninitialised otherwise.
  nbmsg::sim_truth_t truth{};
  truth.utime = 16667;
  truth.frame_number = 1;
  nbmsg::robot_state_t robot{};
  robot.team = nbmsg::team_t::YELLOW;
  robot.id = 3;
  robot.x = -1.5;
  robot.y = 0.25;
  truth.robots.push_back(robot);
  truth.num_robots = 1;
  return truth;
}

TEST(CheckTruth, AcceptsAPlausibleFrame) { EXPECT_FALSE(checkTruth(oneRobotTruth())); }

TEST(CheckTruth, NamesTheFirstImpossibleValue) {
  auto kind = [](auto change) {
    nbmsg::sim_truth_t truth = oneRobotTruth();
    change(truth);
    const auto problem = checkTruth(truth);
    return problem ? problem->kind : std::string("accepted");
  };
  EXPECT_EQ(kind([](auto& t) { t.robots[0].x = std::nan(""); }), "not_finite");
  EXPECT_EQ(kind([](auto& t) { t.robots[0].omega = std::numeric_limits<double>::infinity(); }),
            "not_finite");
  EXPECT_EQ(kind([](auto& t) { t.robots[0].team = 7; }), "unknown_team");
  EXPECT_EQ(kind([](auto& t) { t.robots[0].id = 16; }), "unknown_robot");
  EXPECT_EQ(kind([](auto& t) { t.robots[0].id = -1; }), "unknown_robot");
  EXPECT_EQ(kind([](auto& t) { t.robots[0].y = -100.5; }), "out_of_field");
  EXPECT_EQ(kind([](auto& t) { t.ball.x = 1e6; }), "out_of_field");
  EXPECT_EQ(kind([](auto& t) { t.frame_number = -2; }), "negative_frame");
  // The bound is inclusive: 100 m is still a (silly) position, not a corrupt number.
  EXPECT_EQ(kind([](auto& t) { t.robots[0].x = 100.0; }), "accepted");
}

TEST(CheckVision, RejectsTheWholeFrameForOneBadDetection) {
  nbmsg::vision_frame_t frame{};
  frame.utime = frame.capture_utime = 1000;
  frame.frame_number = 4;
  nbmsg::robot_detection_t good{};
  good.team = nbmsg::team_t::BLUE;
  good.id = 0;
  good.confidence = 1.0F;
  frame.robots = {good, good};
  frame.robots[1].id = 1;
  frame.num_robots = 2;
  EXPECT_FALSE(checkVision(frame));
  frame.robots[1].confidence = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(checkVision(frame));
  EXPECT_EQ(checkVision(frame)->kind, "not_finite");
  frame.robots[1].confidence = 1.0F;
  frame.capture_utime = -1;
  EXPECT_EQ(checkVision(frame)->kind, "negative_time");
}

TEST(CheckTelemetry, TakesABatchWholeOrNotAtAll) {
  nbmsg::nav_telemetry_batch_t batch{};
  batch.utime = 50'000;
  batch.team = nbmsg::team_t::YELLOW;
  nbmsg::nav_telemetry_t robot{};
  robot.utime = 50'000;
  robot.team = nbmsg::team_t::YELLOW;
  robot.robot_id = 2;
  robot.goal_x = 1.0;
  batch.robots = {robot, robot};
  batch.robots[1].robot_id = 5;
  batch.num_robots = 2;
  EXPECT_FALSE(checkTelemetry(batch));
  auto kind = [&batch](auto change) {
    nbmsg::nav_telemetry_batch_t copy = batch;
    change(copy);
    const auto problem = checkTelemetry(copy);
    return problem ? problem->kind : std::string("accepted");
  };
  EXPECT_EQ(kind([](auto& b) { b.team = 4; }), "unknown_team");
  EXPECT_EQ(kind([](auto& b) { b.robots[1].robot_id = 16; }), "unknown_robot");
  EXPECT_EQ(kind([](auto& b) { b.robots[1].goal_y = std::nan(""); }), "bad_goal");
  EXPECT_EQ(kind([](auto& b) { b.robots[0].team = nbmsg::team_t::BLUE; }), "inconsistent_batch");
  EXPECT_EQ(kind([](auto& b) { b.robots[1].utime = 1; }), "inconsistent_batch");
}

}  // namespace
}  // namespace navbench::node
