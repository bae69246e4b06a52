#include "visual_collision_learning/collision/blocked_transition.h"

#include "../support/config_test_support.h"

#include <gtest/gtest.h>

#include <limits>

namespace collision = visual_collision_learning::collision;

namespace {

collision::BlockedTransitionConfig config(double min_expected, double fraction, double still) {
  collision::BlockedTransitionConfig c;
  c.min_expected_motion_px = min_expected;
  c.max_still_fraction = fraction;
  c.still_px = still;
  return c;
}

}  // namespace

TEST(IsBlockedTransition, TheCommandMustMoveTheBodyVisibly) {
  const auto c = config(4.0, 0.25, 1.5);
  // |J dq| = 4 = min_expected_motion_px: counts (>=).
  EXPECT_TRUE(collision::isBlockedTransition({4.0, 0.0}, {0.0, 0.0}, c));
  EXPECT_TRUE(collision::isBlockedTransition({0.0, -4.0}, {0.0, 0.0}, c));
  // Just below: a command this small is never called blocked, even if nothing moved.
  EXPECT_FALSE(collision::isBlockedTransition({3.999, 0.0}, {0.0, 0.0}, c));
  EXPECT_FALSE(collision::isBlockedTransition({0.0, 0.0}, {0.0, 0.0}, c));
}

TEST(IsBlockedTransition, StillFractionBoundary) {
  const auto c = config(4.0, 0.25, 1.5);
  // |J dq| = |(8, 6)| = 10: still when |observed| <= 2.5. |(1.5, 2)| = 2.5 exactly.
  EXPECT_TRUE(collision::isBlockedTransition({8.0, 6.0}, {1.5, 2.0}, c));
  EXPECT_FALSE(collision::isBlockedTransition({8.0, 6.0}, {1.5, 2.001}, c));
  // Moved as predicted, or the opposite way: not blocked.
  EXPECT_FALSE(collision::isBlockedTransition({8.0, 6.0}, {8.0, 6.0}, c));
  EXPECT_FALSE(collision::isBlockedTransition({8.0, 6.0}, {-8.0, -6.0}, c));
}

TEST(IsBlockedTransition, StillPixelsBoundary) {
  // With the fraction test off (0), only |observed| < still_px = 1.5 counts (strictly).
  const auto c = config(4.0, 0.0, 1.5);
  EXPECT_TRUE(collision::isBlockedTransition({100.0, 0.0}, {1.4999, 0.0}, c));
  EXPECT_FALSE(collision::isBlockedTransition({100.0, 0.0}, {1.5, 0.0}, c));
  // still_px = 0 disables that test too: then only an exact zero... is not < 0 either, but 0 <= 0 * |J dq|.
  EXPECT_TRUE(collision::isBlockedTransition({100.0, 0.0}, {0.0, 0.0}, config(4.0, 0.0, 0.0)));
  EXPECT_FALSE(collision::isBlockedTransition({100.0, 0.0}, {0.01, 0.0}, config(4.0, 0.0, 0.0)));
}

TEST(IsBlockedTransition, RejectsNonFiniteMotionsAndBadConfig) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(collision::isBlockedTransition({nan, 0.0}, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(collision::isBlockedTransition({10.0, 0.0}, {0.0, nan}), std::invalid_argument);
  EXPECT_THROW(collision::isBlockedTransition({10.0, 0.0}, {0.0, 0.0}, config(0.0, 0.25, 1.5)), collision::ConfigError);
}

TEST(BlockedTransitionConfig, ValidationNamesTheField) {
  auto field = [](const collision::BlockedTransitionConfig& c) {
    return visual_collision_learning::testing::rejectedField(c);
  };
  EXPECT_EQ(field(config(4.0, 0.25, 1.5)), "(accepted)");
  EXPECT_EQ(field(config(-1.0, 0.25, 1.5)), "collision.blocked.min_expected_motion_px");
  EXPECT_EQ(field(config(4.0, 1.0, 1.5)), "collision.blocked.max_still_fraction");
  EXPECT_EQ(field(config(4.0, 0.25, -0.5)), "collision.blocked.still_px");
  EXPECT_EQ(field(config(4.0, std::numeric_limits<double>::quiet_NaN(), 1.5)), "collision.blocked.max_still_fraction");
}
