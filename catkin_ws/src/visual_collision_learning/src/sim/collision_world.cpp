#include "visual_collision_learning/sim/collision_world.h"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <limits>

#include <array>

namespace visual_collision_learning {
namespace sim {
namespace {

// Bullet's default 4 cm margin would inflate thin links; boxes keep their margin inside, so a
// millimetre is plenty for robust contact normals.
constexpr btScalar kMargin = 0.001;

btTransform toBullet(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), btVector3(t.x(), t.y(), t.z()));
}

struct PenetrationCallback : btCollisionWorld::ContactResultCallback {
  bool hit = false;
  btVector3 point{0, 0, 0};
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (cp.getDistance() < 0 && !hit) {
      hit = true;
      // Report the point on the obstacle (object B of the pair test).
      point = a->getCollisionObject()->getUserIndex() >= 0 ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA();
    }
    return 0;
  }
};

}  // namespace

struct CollisionWorld::Bullet {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  std::array<std::unique_ptr<btBoxShape>, 2> link_shapes;
  std::array<std::unique_ptr<btCollisionObject>, 2> links;
  std::vector<std::unique_ptr<btBoxShape>> obstacle_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> obstacles;

  ~Bullet() {
    for (auto& o : obstacles) world.removeCollisionObject(o.get());
    for (auto& l : links) {
      if (l) world.removeCollisionObject(l.get());
    }
  }
};

CollisionWorld::CollisionWorld(const ArmKinematics& kinematics)
    : kinematics_(kinematics), bullet_(std::make_unique<Bullet>()) {
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d half = 0.5 * kinematics_.linkBoxSize(i);
    bullet_->link_shapes[i] = std::make_unique<btBoxShape>(btVector3(half.x(), half.y(), half.z()));
    bullet_->link_shapes[i]->setMargin(kMargin);
    bullet_->links[i] = std::make_unique<btCollisionObject>();
    bullet_->links[i]->setCollisionShape(bullet_->link_shapes[i].get());
    bullet_->links[i]->setUserIndex(i);
    bullet_->world.addCollisionObject(bullet_->links[i].get());
  }
}

CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::setObstacles(const std::vector<Box>& obstacles) {
  for (auto& o : bullet_->obstacles) bullet_->world.removeCollisionObject(o.get());
  bullet_->obstacles.clear();
  bullet_->obstacle_shapes.clear();
  obstacles_ = obstacles;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Eigen::Vector3d half = 0.5 * obstacles[i].size;
    auto shape = std::make_unique<btBoxShape>(btVector3(half.x(), half.y(), half.z()));
    shape->setMargin(kMargin);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setWorldTransform(toBullet(obstacles[i].pose));
    object->setUserIndex(-1 - static_cast<int>(i));
    bullet_->world.addCollisionObject(object.get());
    bullet_->obstacle_shapes.push_back(std::move(shape));
    bullet_->obstacles.push_back(std::move(object));
  }
}

Contact CollisionWorld::check(const JointVector& q) {
  Contact contact;
  for (int i = 0; i < 2; ++i) bullet_->links[i]->setWorldTransform(toBullet(kinematics_.linkBoxPose(q, i)));
  for (int i = 0; i < 2 && !contact.in_contact; ++i) {
    for (std::size_t k = 0; k < bullet_->obstacles.size(); ++k) {
      PenetrationCallback callback;
      bullet_->world.contactPairTest(bullet_->links[i].get(), bullet_->obstacles[k].get(), callback);
      if (callback.hit) {
        contact.in_contact = true;
        contact.link = i;
        contact.obstacle = static_cast<int>(k);
        contact.point = Eigen::Vector3d(callback.point.x(), callback.point.y(), callback.point.z());
        break;
      }
    }
  }
  return contact;
}

std::vector<double> CollisionWorld::distances(const JointVector& q) {
  std::vector<double> out(bullet_->obstacles.size(), std::numeric_limits<double>::infinity());
  for (int i = 0; i < 2; ++i) {
    const btTransform link = toBullet(kinematics_.linkBoxPose(q, i));
    for (std::size_t k = 0; k < bullet_->obstacles.size(); ++k) {
      btVoronoiSimplexSolver simplex;
      btGjkEpaPenetrationDepthSolver epa;
      btGjkPairDetector gjk(bullet_->link_shapes[i].get(), bullet_->obstacle_shapes[k].get(), &simplex, &epa);
      btGjkPairDetector::ClosestPointInput input;
      input.m_transformA = link;
      input.m_transformB = bullet_->obstacles[k]->getWorldTransform();
      btPointCollector result;
      gjk.getClosestPoints(input, result, nullptr);
      // GJK runs on the shrunken cores and subtracts both margins: the distance of the boxes as built.
      const double d = result.m_hasResult ? result.m_distance : std::numeric_limits<double>::quiet_NaN();
      out[k] = std::min(out[k], d);
    }
  }
  return out;
}

}  // namespace sim
}  // namespace visual_collision_learning
