#include "navbench/common/types.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace navbench {
namespace {

TEST(Types, ParseTeamAcceptsBothColoursAndRejectsOthers) {
  EXPECT_EQ(parseTeam("blue"), Team::kBlue);
  EXPECT_EQ(parseTeam("yellow"), Team::kYellow);
  EXPECT_THROW(parseTeam("green"), std::invalid_argument);
}

TEST(Types, WrapAngleMapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrapAngle(-0.5 - 4.0 * M_PI), -0.5, 1e-12);
}

TEST(Types, UtimeRoundsToNearestMicrosecond) {
  EXPECT_EQ(secondsToUtime(1.0 / 60.0), 16667);
  EXPECT_EQ(secondsToUtime(-0.0000004), 0);
  EXPECT_DOUBLE_EQ(utimeToSeconds(1500000), 1.5);
}

}  // namespace
}  // namespace navbench
