// The end-of-run summary: the JSON the runner reads and the stderr line.

#include "run_summary.hpp"

#include <gtest/gtest.h>

namespace navbench::simnode {
namespace {

RunSummary example() {
  RunSummary s;
  s.exit_code = 3;
  s.reason = "participant(s) a missed the 500 ms deadline for frame 30";
  s.frames = 31;
  s.sim_time_s = 0.5;
  s.wall_time_s = 0.25;
  s.rejected = {{"not_finite", 2}, {"team_mismatch", 1}};
  s.bus_drops = 0;
  return s;
}

TEST(RunSummaryTest, JsonHasTheRunnersKeys) {
  EXPECT_EQ(summaryJson(example()),
            "{\n"
            "  \"bus_drops\": 0,\n"
            "  \"exit_code\": 3,\n"
            "  \"frames\": 31,\n"
            "  \"reason\": \"participant(s) a missed the 500 ms deadline for frame 30\",\n"
            "  \"rejected\": {\n"
            "    \"not_finite\": 2,\n"
            "    \"team_mismatch\": 1\n"
            "  },\n"
            "  \"sim_time_s\": 0.5,\n"
            "  \"wall_time_s\": 0.25\n"
            "}\n");
}

TEST(RunSummaryTest, LineCountsFramesTimesAndRejections) {
  EXPECT_EQ(summaryLine(example()),
            "31 frames, 0.5 s sim in 0.25 s wall (2x real time), 3 rejected inputs");
  RunSummary instant;
  EXPECT_EQ(summaryLine(instant),
            "0 frames, 0 s sim in 0 s wall (0x real time), 0 rejected inputs");
}

}  // namespace
}  // namespace navbench::simnode
