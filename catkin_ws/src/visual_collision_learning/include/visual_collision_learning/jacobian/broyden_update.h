#pragma once

#include <Eigen/Core>

namespace visual_collision_learning {
namespace jacobian {

/// Steps shorter than this [rad] (~6e-5 deg) carry no usable direction: broydenUpdate leaves J unchanged.
constexpr double kBroydenMinStepRad = 1e-6;

/// Broyden's rank-one secant update of an image Jacobian after an observed move (uncalibrated visual servoing,
/// Jägersand 1997; Hosoda & Asada 1994), beyond the paper's fixed per-cell estimate:
/// \f[ {\bf J}^{+} = {\bf J} + \alpha \frac{(\Delta{\bf x} - {\bf J} \Delta{\bf q}) \Delta{\bf q}^T}
///                                            {\Delta{\bf q}^T \Delta{\bf q}} \f]
/// With alpha = 1 the result satisfies the secant condition J+ dq = dx exactly; along directions orthogonal to dq
/// J is unchanged.
/// @param J current Jacobian [px/rad]
/// @param dq commanded (or measured) joint displacement [rad]
/// @param dx observed image displacement of the body [px]
/// @param alpha learning rate in [0, 1]
/// @param min_step_rad when |dq| < min_step_rad, J is returned unchanged (>= 0)
/// @throws std::invalid_argument when an input is not finite, alpha is outside [0, 1] or min_step_rad < 0.
Eigen::Matrix2d broydenUpdate(const Eigen::Matrix2d& J, const Eigen::Vector2d& dq, const Eigen::Vector2d& dx,
                              double alpha, double min_step_rad = kBroydenMinStepRad);

}  // namespace jacobian
}  // namespace visual_collision_learning
