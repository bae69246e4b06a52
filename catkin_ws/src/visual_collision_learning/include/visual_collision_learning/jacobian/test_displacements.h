#pragma once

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

}  // namespace jacobian
}  // namespace visual_collision_learning
