#pragma once

#include <Eigen/Core>

namespace visual_collision_learning {
namespace jacobian {

/// Degrees to radians.
constexpr double degToRad(double degrees) { return degrees * 3.14159265358979323846 / 180.0; }

/// The n1 x n2 grid of joint space over which the image Jacobian J_q is learnt (paper §3.2, §4.2: n1 = n2 = 11
/// over 0 <= q1 <= 50 deg, 50 <= q2 <= 150 deg).
///
/// The grid *nodes* include both ends of each range: cell (i, j), i in [0, n1), j in [0, n2), is centred on
/// \f[ {\bf q}_{ij} = {\bf q}_{min} + \left( i \frac{q_{max,1} - q_{min,1}}{n_1 - 1},\;
///                                          j \frac{q_{max,2} - q_{min,2}}{n_2 - 1} \right) \f]
/// With the defaults the node spacing is 5 deg on q1 and 10 deg on q2, the same as the paper's test displacements.
/// Cells are stored row-major: index(i, j) = i * n2 + j.
struct JacobianGridSpec {
  int n1 = 11;                                             ///< nodes along q1, >= 2
  int n2 = 11;                                             ///< nodes along q2, >= 2
  Eigen::Vector2d q_min{degToRad(0.0), degToRad(50.0)};    ///< lower joint limits of the grid [rad], finite
  Eigen::Vector2d q_max{degToRad(50.0), degToRad(150.0)};  ///< upper joint limits of the grid [rad], > q_min

  /// Throws ConfigError naming the first field out of range ("jacobian_grid.<field>", e.g.
  /// "jacobian_grid.q_max[1]").
  void validate() const;

  /// n1 * n2.
  int cellCount() const { return n1 * n2; }
  /// Row-major index of cell (i, j); no range check.
  int index(int i, int j) const { return i * n2 + j; }
  /// Node spacing (q_max - q_min) / (n - 1) per joint [rad].
  Eigen::Vector2d step() const;
  /// Centre posture q_ij of cell (i, j) [rad]. @throws std::out_of_range when (i, j) is outside the grid.
  Eigen::Vector2d nodePosture(int i, int j) const;
  /// True when q lies in [q_min, q_max] on both joints (limits included).
  bool contains(const Eigen::Vector2d& q) const;
};

}  // namespace jacobian
}  // namespace visual_collision_learning
