#include "visual_collision_learning/jacobian/jacobian_grid_spec.h"

#include "visual_collision_learning/jacobian/config_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace jac = visual_collision_learning::jacobian;

TEST(JacobianGridSpec, DefaultsAreThePapers) {
  const jac::JacobianGridSpec spec;
  EXPECT_EQ(spec.n1, 11);
  EXPECT_EQ(spec.n2, 11);
  EXPECT_EQ(spec.cellCount(), 121);
  EXPECT_DOUBLE_EQ(spec.q_min[0], 0.0);
  EXPECT_DOUBLE_EQ(spec.q_min[1], 50.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(spec.q_max[0], 50.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(spec.q_max[1], 150.0 * M_PI / 180.0);
  EXPECT_NO_THROW(spec.validate());
  // Node spacing 5 deg x 10 deg, the size of the paper's test displacements.
  EXPECT_NEAR(spec.step()[0], 5.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(spec.step()[1], 10.0 * M_PI / 180.0, 1e-15);
}

TEST(JacobianGridSpec, NodesIncludeBothEnds) {
  const jac::JacobianGridSpec spec;
  EXPECT_EQ(spec.nodePosture(0, 0), spec.q_min);
  EXPECT_NEAR(spec.nodePosture(10, 10)[0], spec.q_max[0], 1e-15);
  EXPECT_NEAR(spec.nodePosture(10, 10)[1], spec.q_max[1], 1e-15);
  // Cell (5, 5) sits at (25 deg, 100 deg); cell (2, 7) at (10 deg, 120 deg).
  EXPECT_NEAR(spec.nodePosture(5, 5)[0], 25.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(spec.nodePosture(5, 5)[1], 100.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(spec.nodePosture(2, 7)[0], 10.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(spec.nodePosture(2, 7)[1], 120.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(spec.index(0, 0), 0);
  EXPECT_EQ(spec.index(0, 10), 10);
  EXPECT_EQ(spec.index(1, 0), 11);
  EXPECT_EQ(spec.index(10, 10), 120);
}

TEST(JacobianGridSpec, NodePostureOutsideTheGridThrows) {
  const jac::JacobianGridSpec spec;
  EXPECT_THROW(spec.nodePosture(-1, 0), std::out_of_range);
  EXPECT_THROW(spec.nodePosture(0, 11), std::out_of_range);
  EXPECT_THROW(spec.nodePosture(11, 0), std::out_of_range);
}

TEST(JacobianGridSpec, ContainsIncludesTheLimits) {
  const jac::JacobianGridSpec spec;
  EXPECT_TRUE(spec.contains(spec.q_min));
  EXPECT_TRUE(spec.contains(spec.q_max));
  EXPECT_FALSE(spec.contains(spec.q_min - Eigen::Vector2d(1e-12, 0.0)));
  EXPECT_FALSE(spec.contains(spec.q_max + Eigen::Vector2d(0.0, 1e-12)));
}

TEST(JacobianGridSpec, OutOfRangeNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::function<void(jac::JacobianGridSpec&)>, std::string>> cases{
      {[](jac::JacobianGridSpec& s) { s.n1 = 1; }, "jacobian_grid.n1"},
      {[](jac::JacobianGridSpec& s) { s.n1 = 1001; }, "jacobian_grid.n1"},
      {[](jac::JacobianGridSpec& s) { s.n2 = 0; }, "jacobian_grid.n2"},
      {[nan](jac::JacobianGridSpec& s) { s.q_min[0] = nan; }, "jacobian_grid.q_min[0]"},
      {[](jac::JacobianGridSpec& s) { s.q_max[1] = std::numeric_limits<double>::infinity(); },
       "jacobian_grid.q_max[1]"},
      {[](jac::JacobianGridSpec& s) { s.q_max[0] = s.q_min[0]; }, "jacobian_grid.q_max[0]"},
      {[](jac::JacobianGridSpec& s) { s.q_max[1] = s.q_min[1] - 0.1; }, "jacobian_grid.q_max[1]"},
  };
  for (const auto& c : cases) {
    jac::JacobianGridSpec spec;
    c.first(spec);
    try {
      spec.validate();
      ADD_FAILURE() << "no error for " << c.second;
    } catch (const jac::ConfigError& e) {
      EXPECT_EQ(e.parameter(), c.second);
      EXPECT_EQ(std::string(e.what()).rfind(c.second + ": must be", 0), 0u) << e.what();
    }
  }
}
