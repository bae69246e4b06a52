#include "visual_collision_learning/evaluation/sequential_accumulator.h"

#include "grid_fixture.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ev = visual_collision_learning::evaluation;

namespace {

ev::CommandObservation step(std::uint32_t id, bool found, Eigen::Vector2d q_before, Eigen::Vector2d q_after,
                            Eigen::Vector2d x) {
  ev::CommandObservation o;
  o.id = id;
  o.body_found = found;
  o.body_px = x;
  o.body_displacement_px = Eigen::Vector2d(1, 1);
  o.q_before = q_before;
  o.q_after = q_after;
  return o;
}

}  // namespace

TEST(SequentialAccumulator, PredictsEachBodyPositionFromThePreviousOne) {
  Eigen::Matrix2d J;
  J << 100, 0, 0, 50;  // px/rad
  ev::SequentialAccumulator acc;
  acc.addObservation(step(10, true, {0.5, 0.5}, {0.6, 0.5}, {200, 100}));
  // 11: x^ = (200, 100) + J (0.1, 0) = (210, 100), seen (212, 100): |(2, 0)| / |(10, 0)| = 0.2.
  acc.addObservation(step(11, true, {0.6, 0.5}, {0.7, 0.5}, {212, 100}));
  // 12: x^ = (212, 100) + J (0, 0.1) = (212, 105), seen (212, 103): |(0, 2)| / |(0, 5)| = 0.4.
  acc.addObservation(step(12, true, {0.7, 0.5}, {0.7, 0.6}, {212, 103}));
  acc.addObservation(step(13, false, {0.7, 0.6}, {0.8, 0.6}, {0, 0}));  // lost: no error for 13, none for 15
  acc.addObservation(step(15, true, {0.8, 0.6}, {0.9, 0.6}, {240, 103}));
  acc.addObservation(step(16, true, {0.1, 0.1}, {0.2, 0.1}, {250, 103}));  // does not start where 15 ended
  acc.addObservation(step(17, true, {0.2, 0.1}, {0.3, 0.1}, {999, 999}));  // not a sequence probe
  for (std::uint32_t id : {16u, 15u, 13u, 12u, 11u, 10u}) acc.addProbe(id);
  const ev::SequentialErrors e = acc.evaluate(ev::test::uniformGrid(J));
  EXPECT_EQ(e.commands, 6);
  EXPECT_EQ(e.used, 2);
  EXPECT_NEAR(e.rel.median, 0.4, 1e-12);
  EXPECT_NEAR(e.rel.p90, 0.4, 1e-12);
}

TEST(SequentialAccumulator, NoSequenceIsReportedAsNothing) {
  ev::SequentialAccumulator acc;
  const ev::SequentialErrors e = acc.evaluate(ev::test::twoByTwoGrid());
  EXPECT_EQ(e.commands, 0);
  EXPECT_EQ(e.used, 0);
  EXPECT_TRUE(std::isnan(e.rel.median));
}
