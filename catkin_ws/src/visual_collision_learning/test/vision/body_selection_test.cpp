#include "visual_collision_learning/vision/body_selection.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vision = visual_collision_learning::vision;

namespace {

/// `count` points moving by (vx, vy), all labelled `label`.
void addGroup(std::vector<vision::MotionPoint>& points, vision::MeanShiftResult& clusters, int count, double vx,
              double vy, int label) {
  for (int k = 0; k < count; ++k) {
    vision::MotionPoint p;
    p.displacement = cv::Point2d(vx, vy);
    p.position = cv::Point2d(10.0 * k, 5.0 * label);
    points.push_back(p);
    clusters.labels.push_back(label);
  }
  if (static_cast<int>(clusters.modes.size()) <= label) {
    clusters.modes.resize(label + 1);
    clusters.cluster_sizes.resize(label + 1);
  }
  clusters.cluster_sizes[label] += count;
}

}  // namespace

TEST(BodySelection, PicksTheLargestMeanDisplacementAmongLargeEnoughClusters) {
  std::vector<vision::MotionPoint> points;
  vision::MeanShiftResult clusters;
  addGroup(points, clusters, 6, 0.1, 0.0, 0);   // static background, mean |v| = 0.1
  addGroup(points, clusters, 5, 3.0, 4.0, 1);   // the body, mean |v| = 5
  addGroup(points, clusters, 2, 20.0, 0.0, 2);  // two wild mismatches: too small a cluster
  const vision::BodySelection s = vision::selectBodyCluster(points, clusters, 5, 1.0);
  EXPECT_TRUE(s.found) << s.reason;
  EXPECT_EQ(s.cluster, 1);
  EXPECT_DOUBLE_EQ(s.mean_displacement_norm_px, 5.0);
  EXPECT_TRUE(s.reason.empty());

  const vision::BodySelection any = vision::selectBodyCluster(points, clusters, 2, 1.0);
  EXPECT_EQ(any.cluster, 2) << "with min_cluster_size 2 the mismatches win";
}

TEST(BodySelection, MeanOfNormsNotNormOfMean) {
  // Cluster 0 moves back and forth (+-4 px): the norm of its mean is 0, the mean of its norms 4 (Eq. 2).
  std::vector<vision::MotionPoint> points;
  vision::MeanShiftResult clusters;
  addGroup(points, clusters, 3, 4.0, 0.0, 0);
  addGroup(points, clusters, 3, -4.0, 0.0, 0);
  addGroup(points, clusters, 6, 3.0, 0.0, 1);
  const vision::BodySelection s = vision::selectBodyCluster(points, clusters, 5, 1.0);
  EXPECT_EQ(s.cluster, 0);
  EXPECT_DOUBLE_EQ(s.mean_displacement_norm_px, 4.0);
}

TEST(BodySelection, TiesGoToTheLowerClusterIndex) {
  std::vector<vision::MotionPoint> points;
  vision::MeanShiftResult clusters;
  addGroup(points, clusters, 5, 0.0, 2.0, 0);
  addGroup(points, clusters, 5, 2.0, 0.0, 1);
  EXPECT_EQ(vision::selectBodyCluster(points, clusters, 5, 1.0).cluster, 0);
}

TEST(BodySelection, NothingMovedIsNotFound) {
  std::vector<vision::MotionPoint> points;
  vision::MeanShiftResult clusters;
  addGroup(points, clusters, 20, 0.3, 0.4, 0);  // |v| = 0.5 px: SIFT jitter
  const vision::BodySelection s = vision::selectBodyCluster(points, clusters, 5, 1.0);
  EXPECT_FALSE(s.found);
  EXPECT_EQ(s.cluster, -1);
  EXPECT_NE(s.reason.find("nothing moved"), std::string::npos) << s.reason;
  EXPECT_DOUBLE_EQ(s.mean_displacement_norm_px, 0.5);
  EXPECT_TRUE(vision::selectBodyCluster(points, clusters, 5, 0.49).found);
}

TEST(BodySelection, NoClusterLargeEnoughIsNotFound) {
  std::vector<vision::MotionPoint> points;
  vision::MeanShiftResult clusters;
  addGroup(points, clusters, 4, 5.0, 0.0, 0);
  addGroup(points, clusters, 3, 9.0, 0.0, 1);
  const vision::BodySelection s = vision::selectBodyCluster(points, clusters, 5, 1.0);
  EXPECT_FALSE(s.found);
  EXPECT_NE(s.reason.find("min_cluster_size = 5"), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find("largest has 4"), std::string::npos) << s.reason;
}

TEST(BodySelection, InconsistentInputIsNotFound) {
  std::vector<vision::MotionPoint> points;
  vision::MeanShiftResult clusters;
  EXPECT_FALSE(vision::selectBodyCluster(points, clusters, 1, 0.0).found);
  addGroup(points, clusters, 5, 5.0, 0.0, 0);
  clusters.labels.pop_back();
  EXPECT_FALSE(vision::selectBodyCluster(points, clusters, 1, 0.0).found);
  clusters.labels.push_back(3);
  EXPECT_FALSE(vision::selectBodyCluster(points, clusters, 1, 0.0).found);
}
