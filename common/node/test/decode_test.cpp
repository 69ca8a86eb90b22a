// decodeMessage: every malformed byte string is a `false`, never an exception.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <cmath>
#include <limits>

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
  // lcm-gen's decoder calls string::assign(p, len - 1), which throws for len <= 0.
  // INT32_MIN is left out on purpose: len - 1 overflows to INT32_MAX there and the
  // generated decoder reads 2 GB past the buffer, which no wrapper can catch
  // (docs/reliability.md, open gaps).
  for (std::int32_t length : {0, -1, -5, -100000}) {
    auto bytes = encodedSync();
    setStringLength(bytes, length);
    nbmsg::sync_t out;
    EXPECT_FALSE(decodeMessage(out, bytes.data(), bytes.size())) << "length " << length;
  }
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

}  // namespace
}  // namespace navbench::node
