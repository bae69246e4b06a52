#pragma once

#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/scene_config.h"

#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace sim {

/// The first contact found between an arm link and an obstacle.
struct Contact {
  bool in_contact = false;
  int link = -1;        ///< 0 = link 1, 1 = link 2
  int obstacle = -1;    ///< index into the obstacle list
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< world [m], on the obstacle's surface
};

/// Bullet collision world holding the two link boxes and the box obstacles.
/// Links are not checked against each other or the base (they are stacked in z and share a joint).
class CollisionWorld {
 public:
  explicit CollisionWorld(const ArmKinematics& kinematics);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  void setObstacles(const std::vector<Box>& obstacles);
  const std::vector<Box>& obstacles() const { return obstacles_; }

  /// Places the links at posture q and reports the first link-obstacle contact (penetration > 0).
  Contact check(const JointVector& q);

  /// Smallest distance [m] between the arm (either link) and each obstacle at posture q, in obstacle
  /// order: Bullet's GJK between the boxes (margins excluded), negative when they penetrate (EPA depth).
  /// Ground truth for the evaluator: "an image shows a collision" when it is at most a contact distance.
  std::vector<double> distances(const JointVector& q);

 private:
  struct Bullet;
  const ArmKinematics& kinematics_;
  std::vector<Box> obstacles_;
  std::unique_ptr<Bullet> bullet_;
};

}  // namespace sim
}  // namespace visual_collision_learning
