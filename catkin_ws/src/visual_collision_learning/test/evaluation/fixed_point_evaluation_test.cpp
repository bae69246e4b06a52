#include "visual_collision_learning/evaluation/fixed_point_evaluation.h"

#include "grid_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace vcl = visual_collision_learning;
namespace ev = vcl::evaluation;

TEST(FixedPointErrors, ComparesEachValidCellWithTheToolTip) {
  // The default scene: links 0.30 and 0.25 m, the camera 0.85 m above the arm's plane looking straight down,
  // image up = world +y, f = 600 px. At q = 0 the tip is at (0.55, 0, 0): dq1 moves it along +y at 0.55 m/rad,
  // dq2 at 0.25 m/rad, both straight up the image: J_tip = [[0, 0], [-600 0.55 / 0.85, -600 0.25 / 0.85]].
  const vcl::sim::SceneConfig scene;
  const vcl::sim::ArmKinematics kinematics(scene.arm);
  const vcl::sim::PinholeCamera camera = vcl::sim::makeStereoRig(scene.camera).left;
  auto grid = ev::test::twoByTwoGrid(0.2);
  Eigen::Matrix2d estimate;
  estimate << 0.0, 0.0, -1.1 * 600 * 0.55 / 0.85, -1.1 * 600 * 0.25 / 0.85;  // 10 % too large
  ev::test::setValid(grid, 0, 0, estimate);
  ev::test::setValid(grid, 1, 1, Eigen::Matrix2d::Zero());  // at q = (0.2, 0.2): |0 - J| / |J| = 1
  const ev::FixedPointErrors e = ev::fixedPointErrors(grid, kinematics, camera);
  ASSERT_EQ(e.errors.size(), 2u);
  EXPECT_NEAR(e.errors[0], 0.1, 1e-9);
  EXPECT_NEAR(e.errors[1], 1.0, 1e-12);
  EXPECT_NEAR(e.summary.median, 1.0, 1e-12);
  EXPECT_NEAR(e.summary.p90, 1.0, 1e-12);
}

TEST(FixedPointErrors, NoValidCellNoError) {
  const vcl::sim::SceneConfig scene;
  const ev::FixedPointErrors e = ev::fixedPointErrors(ev::test::twoByTwoGrid(), vcl::sim::ArmKinematics(scene.arm),
                                                      vcl::sim::makeStereoRig(scene.camera).left);
  EXPECT_TRUE(e.errors.empty());
  EXPECT_TRUE(std::isnan(e.summary.median));
}

TEST(FixedPointErrors, AnyMaterialPointOfEitherLink) {
  // A point of link 1, (0.2, 0, 0) in its frame: at q = 0 dq1 moves it along +y at 0.2 m/rad (straight up the
  // image, 600 0.2 / 0.85 px/rad) and dq2 not at all: J = [[0, 0], [-600 0.2 / 0.85, 0]].
  const vcl::sim::SceneConfig scene;
  const vcl::sim::ArmKinematics kinematics(scene.arm);
  const vcl::sim::PinholeCamera camera = vcl::sim::makeStereoRig(scene.camera).left;
  auto grid = ev::test::twoByTwoGrid(0.2);
  Eigen::Matrix2d exact;
  exact << 0.0, 0.0, -600 * 0.2 / 0.85, 0.0;
  ev::test::setValid(grid, 0, 0, exact);
  const Eigen::Vector3d on_link1(0.2, 0.0, 0.0);
  const ev::FixedPointErrors e = ev::fixedPointErrors(grid, kinematics, camera, 1, on_link1);
  ASSERT_EQ(e.errors.size(), 1u);
  EXPECT_NEAR(e.errors[0], 0.0, 1e-9);
  // The same J against the tool tip is far off; the tool-tip form is the general one at (link 2, (L2, 0, 0)).
  EXPECT_EQ(ev::toolTipInLink2(kinematics), Eigen::Vector3d(0.25, 0.0, 0.0));
  EXPECT_EQ(ev::fixedPointErrors(grid, kinematics, camera).errors,
            ev::fixedPointErrors(grid, kinematics, camera, 2, ev::toolTipInLink2(kinematics)).errors);
  EXPECT_GT(ev::fixedPointErrors(grid, kinematics, camera).errors[0], 0.5);
  EXPECT_THROW(ev::fixedPointErrors(grid, kinematics, camera, 3, on_link1), std::invalid_argument);
}
