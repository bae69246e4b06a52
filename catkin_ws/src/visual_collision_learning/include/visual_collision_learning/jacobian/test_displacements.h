#pragma once

#include "visual_collision_learning/jacobian/jacobian_grid_spec.h"

#include <Eigen/Core>

#include <vector>

namespace visual_collision_learning {
namespace jacobian {

/// The four axis-aligned test displacements {+dq1 e1, -dq1 e1, +dq2 e2, -dq2 e2} [rad], in that order.
/// @throws std::invalid_argument when dq1_rad or dq2_rad is not finite and > 0.
std::vector<Eigen::Vector2d> axisTestDisplacements(double dq1_rad, double dq2_rad);

/// The paper's l = 4 test displacements (§4.2): +-5 deg on q1 and +-10 deg on q2, in radians, ordered as
/// axisTestDisplacements(). Their Q = [dq_1 .. dq_4] has singular values sqrt(2) * 10 deg and sqrt(2) * 5 deg, so
/// cond(Q) = 2.
std::vector<Eigen::Vector2d> defaultTestDisplacements();

/// The tests of grid node (i, j): axisTestDisplacements(dq1_rad, dq2_rad), except that a test which would
/// leave the grid's joint range (a node on a joint limit, where the arm would clamp it to nothing) becomes a
/// half-size test inward: on q1 = q_max, +dq1 e1 becomes -dq1/2 e1. Q keeps rank 2 at every node.
/// @throws std::out_of_range when (i, j) is outside the grid; std::invalid_argument as axisTestDisplacements.
std::vector<Eigen::Vector2d> nodeTestDisplacements(const JacobianGridSpec& spec, int i, int j, double dq1_rad,
                                                   double dq2_rad);

}  // namespace jacobian
}  // namespace visual_collision_learning
