#include "visual_collision_learning/collision/geometric_recognizer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "synthetic_depth_scene.h"

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;
using namespace collision::testing;

namespace {

/// A box's 24 features on its top, 10 cm above the table, and a contact locus along its side at the arm's height.
struct Scene {
  std::mt19937 rng{5};
  std::shared_ptr<collision::ContactGeometry> geometry = std::make_shared<collision::ContactGeometry>();
  std::vector<std::vector<float>> clutter_d;

  Scene() {
    geometry->table.normal = Eigen::Vector3d(0, 0, -1);
    geometry->table.offset = kTable;
    for (int i = 0; i < 24; ++i) {
      collision::ObstacleFeature f;
      f.point = Eigen::Vector3d(0.06 + 0.008 * (i % 6), -0.03 + 0.015 * (i / 6), 0.9);
      const std::vector<float> d = randomDescriptor(rng);
      std::copy(d.begin(), d.end(), f.descriptor.begin());
      geometry->obstacle.push_back(f);
    }
    for (int i = 0; i < 10; ++i) geometry->locus.emplace_back(0.05, -0.03 + 0.006 * i, 0.97);
    geometry->revision = collision::ContactGeometry::nextRevision();
    for (int i = 0; i < 40; ++i) clutter_d.push_back(randomDescriptor(rng));
  }
  /// A frame of the box moved by (rotation about the table's normal, shift), with table clutter, and the body at
  /// `body` (3-D, camera frame).
  std::pair<vision::FeatureSet, collision::RecognitionContext> frame(double turn, const Eigen::Vector3d& shift,
                                                                     const Eigen::Vector3d& body) {
    auto depth = std::make_shared<collision::DepthImage>(tableDepth());
    vision::FeatureSet f;
    const Eigen::Vector3d centre(0.08, 0.0, 0.9);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (const auto& o : geometry->obstacle) {
      const std::vector<float> d(o.descriptor.begin(), o.descriptor.end());
      addFeature(f, put(*depth, r * (o.point - centre) + centre + shift), d);
    }
    for (std::size_t i = 0; i < clutter_d.size(); ++i) {  // the table's own texture
      addFeature(f, put(*depth, Eigen::Vector3d(-0.25 + 0.012 * static_cast<double>(i), 0.12, kTable)), clutter_d[i]);
    }
    collision::RecognitionContext c;
    c.body_known = true;
    c.body_px = put(*depth, body, 2);
    c.depth = depth;
    return {f, c};
  }
  /// Where the locus point k lies when the box is moved so.
  Eigen::Vector3d movedLocus(int k, double turn, const Eigen::Vector3d& shift) const {
    const Eigen::Vector3d centre(0.08, 0.0, 0.9);
    return Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * (geometry->locus[static_cast<std::size_t>(k)] - centre) +
           centre + shift;
  }
};

}  // namespace

TEST(GeometricRecognizer, ABodyAtTheLocusIsACollisionAndOneAFewCentimetresOffIsNot) {
  Scene s;
  collision::GeometricRecognizer r(s.geometry);
  EXPECT_EQ(r.name(), "geometric");
  auto [f, c] = s.frame(0.0, Eigen::Vector3d::Zero(), s.geometry->locus[4] + Eigen::Vector3d(-0.002, 0, 0));
  const collision::Recognition hit = r.recognize(f, c);
  EXPECT_TRUE(hit.collision) << hit.reason;
  EXPECT_EQ(hit.recognizer, "geometric");
  EXPECT_EQ(hit.feature_indices.size(), 24u);  // every box feature agrees on the pose; the clutter is on the table
  EXPECT_NEAR(hit.score, 0.012 - 0.002, 1e-4);  // contact_distance_m less the distance
  EXPECT_NE(hit.reason.find("24 agree on its pose"), std::string::npos) << hit.reason;
  auto [f2, c2] = s.frame(0.0, Eigen::Vector3d::Zero(), s.geometry->locus[4] + Eigen::Vector3d(-0.03, 0, 0));
  const collision::Recognition miss = r.recognize(f2, c2);
  EXPECT_FALSE(miss.collision) << miss.reason;
  EXPECT_NE(miss.reason.find("30.0"), std::string::npos) << miss.reason;  // mm from the nearest contact posture
}

TEST(GeometricRecognizer, FindsTheBoxWhereItWasMovedAndTurned) {
  Scene s;
  collision::GeometricRecognizer r(s.geometry);
  const Eigen::Vector3d shift(-0.12, 0.15, 0.0);  // 0.19 m along the table
  const double turn = 0.4;
  auto [f, c] = s.frame(turn, shift, s.movedLocus(7, turn, shift));
  const collision::Recognition at_moved = r.recognize(f, c);
  EXPECT_TRUE(at_moved.collision) << at_moved.reason;
  EXPECT_NE(at_moved.reason.find("moved 19."), std::string::npos) << at_moved.reason;  // the features' centre
  // Where the box stood while learning is no contact once it has moved.
  auto [f2, c2] = s.frame(turn, shift, s.geometry->locus[7]);
  EXPECT_FALSE(r.recognize(f2, c2).collision);
}

TEST(GeometricRecognizer, SaysWhyItRecognisesNothing) {
  Scene s;
  auto [f, c] = s.frame(0.0, Eigen::Vector3d::Zero(), s.geometry->locus[0]);
  collision::GeometricRecognizer empty(std::make_shared<collision::ContactGeometry>());
  EXPECT_NE(empty.recognize(f, c).reason.find("no contact geometry learnt"), std::string::npos);
  collision::GeometricRecognizer r(s.geometry);
  collision::RecognitionContext no_depth = c;
  no_depth.depth = nullptr;
  EXPECT_NE(r.recognize(f, no_depth).reason.find("no depth image"), std::string::npos);
  collision::RecognitionContext no_body = c;
  no_body.body_known = false;
  EXPECT_NE(r.recognize(f, no_body).reason.find("body position is unknown"), std::string::npos);
  // Only three of the box's features in view: no pose agreed by 4.
  vision::FeatureSet few;
  few.keypoints.assign(f.keypoints.begin(), f.keypoints.begin() + 3);
  few.descriptors = f.descriptors.rowRange(0, 3).clone();
  const collision::Recognition r3 = r.recognize(few, c);
  EXPECT_FALSE(r3.collision);
  EXPECT_NE(r3.reason.find("no upright pose"), std::string::npos) << r3.reason;
  collision::RecognitionContext nan_body = c;
  nan_body.body_px.x() = std::nan("");
  EXPECT_THROW(r.recognize(f, nan_body), std::invalid_argument);
}

TEST(GeometricRecognizer, ABoxTippedOverIsNoPose) {
  Scene s;
  collision::GeometricRecognizer r(s.geometry);
  // The same features, rotated 60 degrees about the camera's x axis around the box: not standing on the table.
  auto depth = std::make_shared<collision::DepthImage>(tableDepth());
  vision::FeatureSet f;
  const Eigen::Vector3d centre(0.08, 0.0, 0.9);
  const Eigen::Matrix3d tip = Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const auto& o : s.geometry->obstacle) {
    addFeature(f, put(*depth, tip * (o.point - centre) + centre), std::vector<float>(o.descriptor.begin(), o.descriptor.end()));
  }
  collision::RecognitionContext c;
  c.body_known = true;
  c.body_px = put(*depth, s.geometry->locus[0], 2);
  c.depth = depth;
  const collision::Recognition v = r.recognize(f, c);
  EXPECT_FALSE(v.collision);
  EXPECT_NE(v.reason.find("no upright pose"), std::string::npos) << v.reason;
}

TEST(GeometricRecognizer, RefusesAConfigOutOfRangeNamingTheField) {
  collision::GeometricRecognizerConfig c;
  c.min_inliers = 2;
  try {
    collision::GeometricRecognizer r(std::make_shared<collision::ContactGeometry>(), c);
    ADD_FAILURE();
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.geometric.min_inliers");
  }
  EXPECT_THROW(collision::GeometricRecognizer(nullptr), std::invalid_argument);
}
