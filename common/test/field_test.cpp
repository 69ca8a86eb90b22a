#include "navbench/common/field.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace navbench {
namespace {

TEST(Field, DivisionDimensionsFollowTheRules) {
  const auto b = FieldGeometry::divisionB();
  EXPECT_DOUBLE_EQ(b.length_m, 9.0);
  EXPECT_DOUBLE_EQ(b.defense_width_m, 2.0);
  const auto a = FieldGeometry::byDivision("A");
  EXPECT_DOUBLE_EQ(a.length_m, 12.0);
  EXPECT_DOUBLE_EQ(a.defense_depth_m, 1.8);
  EXPECT_THROW(FieldGeometry::byDivision("C"), std::invalid_argument);
}

// Hand-computed: blue area spans x in [-4.5, -3.5], y in [-1, 1] on division B.
TEST(Field, DefenseAreaSignedDistanceHandCases) {
  const auto f = FieldGeometry::divisionB();
  EXPECT_NEAR(f.defenseAreaSignedDistance(Team::kBlue, Vec2(-3.6, 0.0)), 0.1, 1e-12);
  EXPECT_NEAR(f.defenseAreaSignedDistance(Team::kBlue, Vec2(-3.4, 0.0)), -0.1, 1e-12);
  EXPECT_NEAR(f.defenseAreaSignedDistance(Team::kBlue, Vec2(-4.0, 0.95)), 0.05, 1e-12);
  EXPECT_NEAR(f.defenseAreaSignedDistance(Team::kBlue, Vec2(-3.2, 1.4)), -0.5, 1e-12);
  // Mirrored for yellow.
  EXPECT_NEAR(f.defenseAreaSignedDistance(Team::kYellow, Vec2(3.6, 0.0)), 0.1, 1e-12);
  EXPECT_LT(f.defenseAreaSignedDistance(Team::kYellow, Vec2(-3.6, 0.0)), -6.0);
}

TEST(Field, InsideFieldWithMargin) {
  const auto f = FieldGeometry::divisionB();
  EXPECT_TRUE(f.insideField(Vec2(4.5, 3.0)));
  EXPECT_FALSE(f.insideField(Vec2(4.6, 0.0)));
  EXPECT_TRUE(f.insideField(Vec2(4.7, 0.0), 0.3));
}

}  // namespace
}  // namespace navbench
