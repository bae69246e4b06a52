#include "visual_collision_learning/evaluation/held_out_accumulator.h"

#include "grid_fixture.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ev = visual_collision_learning::evaluation;

namespace {

ev::CommandObservation observation(std::uint32_t id, bool found, Eigen::Vector2d q_before, Eigen::Vector2d q_after,
                                   Eigen::Vector2d dx) {
  ev::CommandObservation o;
  o.id = id;
  o.body_found = found;
  o.body_px = Eigen::Vector2d(100, 100);
  o.body_displacement_px = dx;
  o.q_before = q_before;
  o.q_after = q_after;
  return o;
}

Eigen::Matrix2d jacobian() {
  Eigen::Matrix2d J;
  J << 100, 0, 0, 50;  // px/rad
  return J;
}

}  // namespace

TEST(HeldOutAccumulator, EveryPlannedProbeCountsAndOnlyUsableOnesAreScored) {
  ev::HeldOutAccumulator acc;
  // 1: dq = (0.1, 0) -> J dq = (10, 0) px against (8, 0): 2 px, 2 / 8 = 0.25.
  acc.addObservation(observation(1, true, {0.5, 0.5}, {0.6, 0.5}, {8, 0}));
  // 2: dq = (0, 0.2) -> (0, 10) against (0, 12.5): 2.5 px, 2.5 / 12.5 = 0.2.
  acc.addObservation(observation(2, true, {0.5, 0.5}, {0.5, 0.7}, {0, 12.5}));
  acc.addObservation(observation(3, false, {0.5, 0.5}, {0.6, 0.5}, {8, 0}));  // body not found: unused
  acc.addObservation(observation(5, true, {0.5, 0.5}, {0.6, 0.5}, {80, 0}));  // not a held-out probe
  for (std::uint32_t id : {1u, 2u, 3u, 4u}) acc.addProbe(id);                    // 4: no observation at all
  const ev::HeldOutErrors e = acc.evaluate(ev::test::uniformGrid(jacobian()));
  EXPECT_EQ(e.planned, 4);
  EXPECT_EQ(e.used, 2);
  EXPECT_NEAR(e.rel.median, 0.25, 1e-12);  // upper median of {0.2, 0.25}
  EXPECT_NEAR(e.rel.p90, 0.25, 1e-12);
  EXPECT_NEAR(e.median_abs_error_px, 2.5, 1e-12);
}

TEST(HeldOutAccumulator, AGridWithoutValidCellsPredictsNothing) {
  ev::HeldOutAccumulator acc;
  acc.addObservation(observation(1, true, {0.5, 0.5}, {0.6, 0.5}, {8, 0}));
  acc.addProbe(1);
  const ev::HeldOutErrors e = acc.evaluate(ev::test::twoByTwoGrid());
  EXPECT_EQ(e.planned, 1);
  EXPECT_EQ(e.used, 0);
  EXPECT_TRUE(std::isnan(e.rel.median));
  EXPECT_TRUE(std::isnan(e.median_abs_error_px));
}
