#include "visual_collision_learning/evaluation/jacobian_accumulator.h"

#include "grid_fixture.h"

#include <gtest/gtest.h>

namespace vcl = visual_collision_learning;
namespace ev = vcl::evaluation;

namespace {

ev::CommandObservation observation(std::uint32_t id, Eigen::Vector2d q_before, Eigen::Vector2d q_after,
                                   Eigen::Vector2d x, Eigen::Vector2d dx) {
  ev::CommandObservation o;
  o.id = id;
  o.body_found = true;
  o.body_px = x;
  o.body_displacement_px = dx;
  o.q_before = q_before;
  o.q_after = q_after;
  return o;
}

}  // namespace

TEST(JacobianAccumulator, WritesTheOldKeysAndTheNewBlocksBesideThem) {
  const vcl::sim::SceneConfig scene;
  ev::JacobianAccumulator acc(scene.arm, vcl::sim::makeStereoRig(scene.camera).left);
  EXPECT_FALSE(acc.hasData());
  Eigen::Matrix2d J;
  J << 100, 0, 0, 50;
  acc.addLearningProbe(1);
  EXPECT_TRUE(acc.hasData());
  // A held-out probe: J dq = (10, 0) against (8, 0): relative 0.25, 2 px.
  acc.addObservation(observation(2, {0.5, 0.5}, {0.6, 0.5}, {0, 0}, {8, 0}));
  acc.addPrediction(2, {Eigen::Vector2d(8, 0), Eigen::Vector2d(10, 0), Eigen::Vector2d(9, 0)});
  acc.addHeldOutProbe(2);
  acc.addHeldOutProbe(3);  // planned, never observed
  // A sequence of two: x^ = (200, 100) + (0, 5), seen (200, 106): 1 / 5 = 0.2.
  acc.addObservation(observation(4, {0.5, 0.5}, {0.5, 0.6}, {200, 100}, {0, 5}));
  acc.addObservation(observation(5, {0.5, 0.6}, {0.5, 0.7}, {200, 106}, {0, 6}));
  acc.addSequenceProbe(4);
  acc.addSequenceProbe(5);
  const std::string dump = acc.block(ev::test::uniformGrid(J)).dump();
  const char* expected =
      "  \"held_out_count\": 1,\n"
      "  \"prediction_median_rel_error\": 0.25,\n"
      "  \"online_prediction_median_rel_error\": 0.125,\n"
      "  \"online_predictions\": 1,\n"
      "  \"held_out\": {\n"
      "    \"planned\": 2,\n"
      "    \"used\": 1,\n"
      "    \"median_rel_error\": 0.25,\n"
      "    \"p90_rel_error\": 0.25,\n"
      "    \"median_abs_error_px\": 2\n"
      "  },\n"
      "  \"sequential\": {\n"
      "    \"commands\": 2,\n"
      "    \"used\": 1,\n"
      "    \"median_rel_error\": 0.2,\n"
      "    \"p90_rel_error\": 0.2\n"
      "  },\n"
      "  \"fixed_point\": {\n";
  EXPECT_NE(dump.find(expected), std::string::npos) << dump;
  // No true samples: every cell is valid but none has a reference.
  EXPECT_EQ(dump.find("{\n  \"cells\": 4,\n  \"valid_cells\": 4,\n  \"cells_with_truth\": 0,\n"
                      "  \"median_rel_error\": null,\n  \"p90_rel_error\": null,\n"),
            0u)
      << dump;
  EXPECT_NE(dump.find("\"cell_rel_error\": [[null, null], [null, null]]"), std::string::npos) << dump;
}

TEST(JacobianAccumulator, TrackedPointOnlyWithAPointAndAgainstThatPoint) {
  const vcl::sim::SceneConfig scene;
  ev::JacobianAccumulator acc(scene.arm, vcl::sim::makeStereoRig(scene.camera).left);
  acc.addLearningProbe(1);
  // Cell (0, 0) at q = 0 holds the exact J of link 1's point (0.2, 0, 0) (see FixedPointErrors); cell (1, 1)
  // holds zero: |0 - J| / |J| = 1 against any point.
  auto grid = ev::test::twoByTwoGrid(0.2);
  Eigen::Matrix2d exact;
  exact << 0.0, 0.0, -600 * 0.2 / 0.85, 0.0;
  ev::test::setValid(grid, 0, 0, exact);
  ev::test::setValid(grid, 1, 1, Eigen::Matrix2d::Zero());
  EXPECT_EQ(acc.block(grid).dump().find("tracked_point"), std::string::npos);  // no tracked observations
  const std::string dump = acc.block(grid, ev::MaterialPoint{1, Eigen::Vector3d(0.2, 0, 0)}).dump();
  // Nearest rank over {0, 1}: the upper median and p90 are both 1.
  EXPECT_NE(dump.find("  \"fixed_point\": {\n"), std::string::npos) << dump;
  EXPECT_NE(dump.find("  },\n  \"tracked_point\": {\n    \"median_rel_error\": 1,\n    \"p90_rel_error\": 1\n  },\n"
                      "  \"cell_rel_error\""),
            std::string::npos)
      << dump;
  const ev::FixedPointErrors e =
      ev::fixedPointErrors(grid, vcl::sim::ArmKinematics(scene.arm), vcl::sim::makeStereoRig(scene.camera).left, 1,
                           Eigen::Vector3d(0.2, 0, 0));
  ASSERT_EQ(e.errors.size(), 2u);
  EXPECT_NEAR(e.errors[0], 0.0, 1e-9);
  EXPECT_NEAR(e.errors[1], 1.0, 1e-12);
}
