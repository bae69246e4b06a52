#include "visual_collision_learning/sim/collision_world.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sim = visual_collision_learning::sim;

namespace {

/// A box obstacle of edge 0.1 m whose centre is at (x, y), standing over the arm's plane.
sim::Box post(double x, double y, double yaw = 0.0) {
  sim::Box b;
  b.name = "post";
  b.pose = Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  b.size = Eigen::Vector3d(0.1, 0.1, 0.2);
  return b;
}

}  // namespace

// Default arm: link 1 is 0.30 long and 0.06 wide; at q = (0, 90 deg) link 1 lies along +x and link 2 points
// along +y from (0.3, 0). Link 1's box spans y in [-0.03, 0.03] along x; link 2's spans x in [0.275, 0.325].
TEST(CollisionWorld, DistanceIsTheGapBetweenTheArmAndEachObstacle) {
  const sim::ArmKinematics kinematics{sim::ArmConfig()};
  sim::CollisionWorld world(kinematics);
  const sim::JointVector q(0.0, M_PI / 2);
  // Below link 1 at x = 0.15: the post's face at y = -0.08, link 1's side at y = -0.03: 5 cm apart.
  // Far to the left of link 2 (x = -0.2): its face at x = -0.15, farther than link 1's start.
  world.setObstacles({post(0.15, -0.13), post(-0.2, 0.5)});
  const std::vector<double> d = world.distances(q);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0], 0.05, 1e-4);
  EXPECT_GT(d[1], 0.15);
  EXPECT_FALSE(world.check(q).in_contact);
}

TEST(CollisionWorld, DistanceIsZeroOrNegativeInContactAndThereIsNoneWithoutObstacles) {
  const sim::ArmKinematics kinematics{sim::ArmConfig()};
  sim::CollisionWorld world(kinematics);
  const sim::JointVector q(0.0, M_PI / 2);
  EXPECT_TRUE(world.distances(q).empty());
  world.setObstacles({post(0.15, -0.07)});  // face at y = -0.02: 1 cm into link 1
  const std::vector<double> d = world.distances(q);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_LT(d[0], 0.0);
  EXPECT_NEAR(d[0], -0.01, 2e-3);
  EXPECT_TRUE(world.check(q).in_contact);
}
