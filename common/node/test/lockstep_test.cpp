// The participant side of the lockstep, on LCM's in-process bus (memq://): which messages
// close a frame, when SYNC goes out, and who ends the run, for both tick sources.

#include "navbench/node/lockstep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nbmsg/sync_t.hpp"
#include "nbmsg/team_t.hpp"

namespace navbench::node {
namespace {

nbmsg::vision_frame_t vision(std::int64_t frame, std::int64_t utime) {
  nbmsg::vision_frame_t msg{};
  msg.utime = utime;
  msg.capture_utime = utime - 1000;
  msg.frame_number = frame;
  msg.sim_frame = frame;
  msg.num_robots = 0;
  msg.num_balls = 0;
  return msg;
}

nbmsg::sim_truth_t truth(std::int64_t frame, std::int64_t utime) {
  nbmsg::sim_truth_t msg{};
  msg.utime = utime;
  msg.frame_number = frame;
  msg.num_robots = 0;
  return msg;
}

nbmsg::process_status_t status(const std::string& who, std::int8_t state) {
  nbmsg::process_status_t msg{};
  msg.participant = who;
  msg.state = state;
  msg.num_counters = 0;
  return msg;
}

struct Recorded {
  std::vector<std::int64_t> frames;
  std::vector<bool> from_truth;
  std::vector<std::int64_t> syncs;
};

// Publishes `before_run` on a memq bus, then runs a participant with `source` until it
// leaves; what it ticked and synced.
Recorded play(const TickSource& source, const std::function<void(Bus&)>& before_run,
              int* exit_code = nullptr, BadInputReport* report_out = nullptr) {
  Bus bus("lockstep_test", "memq://");
  Recorded seen;
  bus.subscribe<nbmsg::sync_t>(kChannelSync, [&](const nbmsg::sync_t& sync, const std::string&) {
    seen.syncs.push_back(sync.frame_number);
  });
  LockstepParticipant participant(bus, "tester", "0", "", source, [&](const FrameTick& tick) {
    seen.frames.push_back(tick.frame_number);
    seen.from_truth.push_back(tick.truth != nullptr);
    EXPECT_EQ((tick.truth != nullptr), (tick.vision == nullptr));
  });
  before_run(bus);
  const int code = participant.run(std::chrono::milliseconds(2000));
  // The SYNCs it published while handling are queued behind the STOPPING that ended
  // run(): hand them to the recorder above.
  for (int i = 0; i < 100 && bus.handleFor(0) > 0; ++i) {
  }
  if (exit_code != nullptr) *exit_code = code;
  if (report_out != nullptr) *report_out = bus.report();
  return seen;
}

TEST(Lockstep, TruthTickSyncsEveryFrameAndIgnoresVision) {
  const Recorded seen = play(TickSource{}, [](Bus& bus) {
    for (int k = 0; k < 3; ++k) {
      bus.publish(kChannelVision, vision(k, 1000 * k));
      bus.publish(kChannelTruth, truth(k, 1000 * k));
    }
    bus.publish(kChannelStatus, status(kSimulatorName, nbmsg::process_status_t::STATE_STOPPING));
  });
  EXPECT_EQ(seen.frames, (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(seen.from_truth, (std::vector<bool>{true, true, true}));
  EXPECT_EQ(seen.syncs, (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(Lockstep, VisionTickClosesEveryVisionFrameWithoutSync) {
  TickSource source{TickKind::kVision, "ssl-gateway"};
  int code = -1;
  const Recorded seen = play(
      source,
      [](Bus& bus) {
        bus.publish(kChannelTruth, truth(7, 7000));  // a SIM_TRUTH closes nothing here
        for (int k = 0; k < 3; ++k) bus.publish(kChannelVision, vision(k, 20000 + 16667 * k));
        // the simulator's STOPPING is not the owner's: the participant stays
        bus.publish(kChannelStatus,
                    status(kSimulatorName, nbmsg::process_status_t::STATE_STOPPING));
        bus.publish(kChannelVision, vision(3, 80000));
        bus.publish(kChannelStatus, status("ssl-gateway", nbmsg::process_status_t::STATE_STOPPING));
      },
      &code);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(seen.frames, (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(seen.from_truth, (std::vector<bool>(4, false)));
  EXPECT_TRUE(seen.syncs.empty());
}

TEST(Lockstep, VisionTickSkipsStaleAndCorruptFrames) {
  TickSource source{TickKind::kVision, "ssl-gateway"};
  BadInputReport report("lockstep_test");
  const Recorded seen = play(
      source,
      [](Bus& bus) {
        bus.publish(kChannelVision, vision(0, 50000));
        bus.publish(kChannelVision, vision(1, 50000));  // not after the last tick
        bus.publish(kChannelVision, vision(2, 40000));  // earlier
        nbmsg::vision_frame_t bad = vision(3, 60000);
        nbmsg::robot_detection_t robot{};
        robot.team = nbmsg::team_t::BLUE;
        robot.x = std::nan("");  // checkVision rejects the frame
        bad.robots.push_back(robot);
        bad.num_robots = 1;
        bus.publish(kChannelVision, bad);
        bus.publish(kChannelVision, vision(4, 66667));
        bus.publish(kChannelStatus, status("ssl-gateway", nbmsg::process_status_t::STATE_FAILED));
      },
      nullptr, &report);
  EXPECT_EQ(seen.frames, (std::vector<std::int64_t>{0, 4}));
  EXPECT_EQ(report.counts().at("tick_vision_out_of_order"), 2);
}

TEST(Lockstep, OwnerFailureEndsTheRunWithStatusTwo) {
  TickSource source{TickKind::kVision, "ssl-gateway"};
  int code = -1;
  play(
      source,
      [](Bus& bus) {
        bus.publish(kChannelVision, vision(0, 1000));
        bus.publish(kChannelStatus, status("ssl-gateway", nbmsg::process_status_t::STATE_FAILED));
      },
      &code);
  EXPECT_EQ(code, 2);
}

TEST(Lockstep, TickOptions) {
  Args args("t", "");
  declareTickOptions(args);
  const char* argv[] = {"t", "--tick", "vision", "--tick-owner", "ssl-gateway"};
  ASSERT_TRUE(args.parse(5, const_cast<char**>(argv)));
  const TickSource source = tickSource(args);
  EXPECT_EQ(source.kind, TickKind::kVision);
  EXPECT_EQ(source.owner, "ssl-gateway");

  Args defaults("t", "");
  declareTickOptions(defaults);
  const char* none[] = {"t"};
  ASSERT_TRUE(defaults.parse(1, const_cast<char**>(none)));
  EXPECT_EQ(tickSource(defaults).kind, TickKind::kTruth);
  EXPECT_EQ(tickSource(defaults).owner, kSimulatorName);

  Args bad("t", "");
  declareTickOptions(bad);
  const char* wrong[] = {"t", "--tick", "wall"};
  ASSERT_TRUE(bad.parse(3, const_cast<char**>(wrong)));
  EXPECT_THROW(tickSource(bad), std::invalid_argument);
}

}  // namespace
}  // namespace navbench::node
