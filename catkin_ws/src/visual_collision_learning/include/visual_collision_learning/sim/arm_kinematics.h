#pragma once

#include "visual_collision_learning/sim/scene_config.h"

#include <Eigen/Geometry>

namespace visual_collision_learning {
namespace sim {

using JointVector = Eigen::Vector2d;  ///< [rad]

/// Poses of the arm's frames in world (REP 103), for a posture q.
struct ArmPoses {
  Eigen::Isometry3d link1;  ///< origin at joint 1, x along link 1
  Eigen::Isometry3d link2;  ///< origin at joint 2, x along link 2
  Eigen::Isometry3d tool;   ///< link 2's tip, same orientation as link 2
};

/// Forward kinematics of the planar 2-link arm. The learner never sees this: it is ground truth.
class ArmKinematics {
 public:
  explicit ArmKinematics(const ArmConfig& config) : config_(config) {}

  /// \f[ p_2 = L_1 (\cos q_1, \sin q_1),\; p_{tool} = p_2 + L_2 (\cos(q_1+q_2), \sin(q_1+q_2)) \f]
  ArmPoses poses(const JointVector& q) const;

  /// Centre of link i's collision/render box in world, for posture q (i = 0 or 1).
  Eigen::Isometry3d linkBoxPose(const JointVector& q, int link) const;
  Eigen::Vector3d linkBoxSize(int link) const;

  /// q clamped into [q_min, q_max].
  JointVector clamp(const JointVector& q) const;
  bool withinLimits(const JointVector& q) const;

  const ArmConfig& config() const { return config_; }

 private:
  ArmConfig config_;
};

}  // namespace sim
}  // namespace visual_collision_learning
