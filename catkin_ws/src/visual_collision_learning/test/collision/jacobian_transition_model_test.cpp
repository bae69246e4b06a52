#include "visual_collision_learning/collision/jacobian_transition_model.h"

#include <gtest/gtest.h>

#include <limits>
#include <memory>

namespace collision = visual_collision_learning::collision;
namespace jac = visual_collision_learning::jacobian;

namespace {

/// The default 11 x 11 grid with J_ij = (i + 1) * J0 in every cell.
std::shared_ptr<const jac::JacobianGrid> scaledGrid(const Eigen::Matrix2d& J0) {
  auto grid = std::make_shared<jac::JacobianGrid>();
  for (int i = 0; i < grid->spec().n1; ++i) {
    for (int j = 0; j < grid->spec().n2; ++j) {
      jac::JacobianCell c;
      c.valid = true;
      c.J = (i + 1) * J0;
      c.samples = 4;
      grid->setCell(i, j, c);
    }
  }
  return grid;
}

collision::Transition transition(const Eigen::Vector2d& x, const Eigen::Vector2d& q, const Eigen::Vector2d& dq) {
  collision::Transition t;
  t.x = x;
  t.q = q;
  t.dq = dq;
  return t;
}

}  // namespace

TEST(JacobianTransitionModel, PredictsEq5AtANode) {
  Eigen::Matrix2d J0;
  J0 << 120.0, -30.0, 40.0, 200.0;  // px/rad
  const auto grid = scaledGrid(J0);
  const collision::JacobianTransitionModel model(grid);
  EXPECT_EQ(model.name(), "jacobian");
  // At node (0, 3): J = J0. J0 (0.05, -0.1) = (6 + 3, 2 - 20) = (9, -18) px.
  const Eigen::Vector2d q0 = grid->spec().nodePosture(0, 3);
  const Eigen::Vector2d x(100.0, 200.0);
  const Eigen::Vector2d p = model.predict(transition(x, q0, Eigen::Vector2d(0.05, -0.1)));
  EXPECT_NEAR(p.x(), 109.0, 1e-12);
  EXPECT_NEAR(p.y(), 182.0, 1e-12);
  // At node (2, 3): J = 3 J0, so the motion triples: (27, -54) px.
  const Eigen::Vector2d m = model.predictedMotion(grid->spec().nodePosture(2, 3), Eigen::Vector2d(0.05, -0.1));
  EXPECT_NEAR(m.x(), 27.0, 1e-12);
  EXPECT_NEAR(m.y(), -54.0, 1e-12);
}

TEST(JacobianTransitionModel, AGridWithoutValidCellIsReportedNotNaN) {
  const collision::JacobianTransitionModel model(std::make_shared<jac::JacobianGrid>());
  const collision::Transition t = transition(Eigen::Vector2d(1, 2), Eigen::Vector2d(0.1, 1.0), Eigen::Vector2d(0.1, 0));
  try {
    model.predict(t);
    ADD_FAILURE() << "predicted with an empty grid";
  } catch (const collision::PredictionUnavailable& e) {
    EXPECT_NE(std::string(e.what()).find("no valid cell"), std::string::npos) << e.what();
  }
}

TEST(JacobianTransitionModel, RejectsNullGridAndNonFiniteTransitions) {
  EXPECT_THROW(collision::JacobianTransitionModel(nullptr), std::invalid_argument);
  const collision::JacobianTransitionModel model(scaledGrid(Eigen::Matrix2d::Identity()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(model.predict(transition(Eigen::Vector2d(nan, 0), Eigen::Vector2d(0.1, 1), Eigen::Vector2d(0, 0))),
               std::invalid_argument);
  EXPECT_THROW(model.predict(transition(Eigen::Vector2d(0, 0), Eigen::Vector2d(0.1, 1), Eigen::Vector2d(0, nan))),
               std::invalid_argument);
  EXPECT_THROW(model.predict(collision::Transition()), std::invalid_argument);  // all NaN by default
}
