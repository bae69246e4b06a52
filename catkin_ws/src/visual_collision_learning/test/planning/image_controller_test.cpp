#include "visual_collision_learning/planning/image_controller.h"

#include "jacobian_fixture.h"

#include "visual_collision_learning/planning/config_error.h"

#include <gtest/gtest.h>

namespace jac = visual_collision_learning::jacobian;
namespace planning = visual_collision_learning::planning;

namespace {

/// The same J in every cell over [0, 1]^2 rad (or no valid cell).
jac::JacobianGrid grid(const Eigen::Matrix2d& J, bool valid = true) {
  return planning::test::uniformJacobianGrid(J, 0.0, 1.0, valid);
}

Eigen::Matrix2d someJ() {
  Eigen::Matrix2d J;
  J << 200, 50, -40, 150;  // px/rad
  return J;
}

}  // namespace

TEST(ImageController, TheJointStepMovesTheBodyByTheImageStep) {
  planning::ControllerConfig c;
  c.damping = 0;  // the plain inverse: J dq = dx exactly
  const planning::ControlStep s = planning::controlStep(grid(someJ()), {0.5, 0.5}, {100, 100}, {110, 95}, c);
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_EQ(s.dx, Eigen::Vector2d(10, -5));
  EXPECT_TRUE((someJ() * s.dq).isApprox(Eigen::Vector2d(10, -5), 1e-12));
  EXPECT_FALSE(s.scaled);
  // Damped: a little short of the step, in nearly the same direction.
  const planning::ControlStep d = planning::controlStep(grid(someJ()), {0.5, 0.5}, {100, 100}, {110, 95});
  ASSERT_TRUE(d.ok);
  const Eigen::Vector2d moved = someJ() * d.dq;
  EXPECT_LT(moved.norm(), s.dx.norm());
  EXPECT_GT(moved.normalized().dot(s.dx.normalized()), 0.999);
}

TEST(ImageController, ALargeStepIsScaledDownOnItsLargestJoint) {
  planning::ControllerConfig c;
  c.damping = 0;
  c.max_joint_step = 0.05;
  const planning::ControlStep s = planning::controlStep(grid(someJ()), {0.5, 0.5}, {0, 0}, {400, 0}, c);
  ASSERT_TRUE(s.ok);
  EXPECT_TRUE(s.scaled);
  EXPECT_NEAR(s.dq.cwiseAbs().maxCoeff(), 0.05, 1e-12);
  EXPECT_GT((someJ() * s.dq).normalized().x(), 0.999);  // still towards the target
}

TEST(ImageController, NoJacobianOrNonFiniteInputIsNotOkWithAReason) {
  const planning::ControlStep none = planning::controlStep(grid(someJ(), false), {0.5, 0.5}, {0, 0}, {10, 0});
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("Jacobian"), std::string::npos);
  const planning::ControlStep nan = planning::controlStep(grid(someJ()), {0.5, std::nan("")}, {0, 0}, {10, 0});
  EXPECT_FALSE(nan.ok);
  EXPECT_NE(nan.reason.find("finite"), std::string::npos);
  planning::ControllerConfig c;
  c.max_joint_step = 0;
  try {
    planning::controlStep(grid(someJ()), {0.5, 0.5}, {0, 0}, {10, 0}, c);
    FAIL() << "no exception";
  } catch (const planning::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "planning.controller.max_joint_step");
  }
}
