#include "visual_collision_learning/sim/arm_kinematics.h"

#include <algorithm>
#include <cmath>

namespace visual_collision_learning {
namespace sim {

ArmPoses ArmKinematics::poses(const JointVector& q) const {
  ArmPoses p;
  p.link1 = Eigen::Isometry3d::Identity();
  p.link1.rotate(Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()));
  p.link2 = p.link1;
  p.link2.translate(Eigen::Vector3d(config_.link_length[0], 0.0, 0.0));
  p.link2.rotate(Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitZ()));
  p.tool = p.link2;
  p.tool.translate(Eigen::Vector3d(config_.link_length[1], 0.0, 0.0));
  return p;
}

Eigen::Isometry3d ArmKinematics::linkBoxPose(const JointVector& q, int link) const {
  const ArmPoses p = poses(q);
  // Each box spans its link from joint to joint (plus half a width at each end, to cover the joint);
  // link 2 rides on top of link 1 so that the two never overlap in space.
  Eigen::Isometry3d box = link == 0 ? p.link1 : p.link2;
  const double z = link == 0 ? 0.0 : 0.5 * (config_.link_thickness[0] + config_.link_thickness[1]);
  box.translate(Eigen::Vector3d(0.5 * config_.link_length[link], 0.0, z));
  return box;
}

Eigen::Vector3d ArmKinematics::linkBoxSize(int link) const {
  return Eigen::Vector3d(config_.link_length[link] + config_.link_width[link], config_.link_width[link],
                         config_.link_thickness[link]);
}

JointVector ArmKinematics::clamp(const JointVector& q) const {
  return JointVector(std::clamp(q[0], config_.q_min[0], config_.q_max[0]),
                     std::clamp(q[1], config_.q_min[1], config_.q_max[1]));
}

bool ArmKinematics::withinLimits(const JointVector& q) const {
  for (int i = 0; i < 2; ++i) {
    if (q[i] < config_.q_min[i] || q[i] > config_.q_max[i]) return false;
  }
  return true;
}

}  // namespace sim
}  // namespace visual_collision_learning
