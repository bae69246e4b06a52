#include "visual_collision_learning/collision/memory_index.h"

#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/features2d.hpp>
#include <vector>

#include "../support/synthetic_texture.h"

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;

namespace {

collision::CollisionFeatureMemory memoryOf(const cv::Mat& descriptors) {
  collision::CollisionMemoryConfig c;
  c.dedup_distance = 0.0;  // keep every row, so that memory index j is row j
  c.max_entries = 100000;
  collision::CollisionFeatureMemory memory(c);
  for (int j = 0; j < descriptors.rows; ++j) {
    collision::CollisionFeature f;
    std::copy(descriptors.ptr<float>(j), descriptors.ptr<float>(j) + vision::kDescriptorSize, f.descriptor.begin());
    f.keypoint.x = static_cast<float>(j);
    f.keypoint.size = 4.0f;
    memory.add(f);
  }
  return memory;
}

vision::FeatureSet frameOf(const cv::Mat& descriptors) {
  vision::FeatureSet f;
  f.descriptors = descriptors.clone();
  f.keypoints.resize(static_cast<std::size_t>(descriptors.rows));
  return f;
}

/// What brute force gives: cv::BFMatcher knnMatch k = 2, NORM_L2, then the same tests.
std::vector<collision::MemoryMatch> bruteForce(const cv::Mat& queries, const cv::Mat& memory, double match_distance,
                                               double ratio) {
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  bf.knnMatch(queries, memory, knn, 2);
  std::vector<collision::MemoryMatch> out;
  for (const auto& m : knn) {
    if (m.empty() || !(m[0].distance < match_distance)) continue;
    if (m.size() > 1 && !(m[0].distance < ratio * m[1].distance)) continue;
    out.push_back(
        collision::MemoryMatch{m[0].queryIdx, m[0].trainIdx, m[0].distance, m.size() > 1 ? m[1].distance : 0.0f});
  }
  return out;
}

void expectSameMatches(const std::vector<collision::MemoryMatch>& ours,
                       const std::vector<collision::MemoryMatch>& brute) {
  ASSERT_EQ(ours.size(), brute.size());
  for (std::size_t k = 0; k < ours.size(); ++k) {
    EXPECT_EQ(ours[k].feature, brute[k].feature);
    EXPECT_EQ(ours[k].memory, brute[k].memory) << "keypoint " << ours[k].feature;
    EXPECT_NEAR(ours[k].distance, brute[k].distance, 1e-3f);
  }
}

/// SIFT descriptors of a seeded synthetic texture (the vision tests' fixture).
cv::Mat siftDescriptors(std::uint64_t seed) {
  const cv::Mat image = visual_collision_learning::test_support::syntheticTexture(cv::Size(640, 480), seed);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  cv::SIFT::create()->detectAndCompute(image, cv::noArray(), keypoints, descriptors);
  return descriptors;
}

}  // namespace

TEST(MemoryIndex, AnEmptyIndexMatchesNothing) {
  const collision::MemoryIndex index;
  EXPECT_EQ(index.size(), 0u);
  EXPECT_FALSE(index.isCurrent(collision::CollisionFeatureMemory()));
  cv::Mat q = cv::Mat::zeros(3, vision::kDescriptorSize, CV_32F);
  EXPECT_TRUE(index.match(frameOf(q), 200.0, 0.8).empty());
}

TEST(MemoryIndex, HandWorkedNeighboursAndTheRatioTest) {
  // Memory: 200 e0 + 40 e1, 200 e0 + 40 e2, 200 e3. Query 200 e0 is 40 from the first two: the ratio test fails.
  cv::Mat m = cv::Mat::zeros(3, vision::kDescriptorSize, CV_32F);
  m.at<float>(0, 0) = 200;
  m.at<float>(0, 1) = 40;
  m.at<float>(1, 0) = 200;
  m.at<float>(1, 2) = 40;
  m.at<float>(2, 3) = 200;
  const collision::CollisionFeatureMemory memory = memoryOf(m);
  const collision::MemoryIndex index(memory);
  EXPECT_TRUE(index.isCurrent(memory));
  cv::Mat q = cv::Mat::zeros(3, vision::kDescriptorSize, CV_32F);
  q.at<float>(0, 0) = 200;                           // ties 40 / 40: rejected
  q.at<float>(1, 0) = 200, q.at<float>(1, 1) = 40;   // exactly entry 0: d1 = 0, d2 = 40 * sqrt(2)
  q.at<float>(2, 3) = 200, q.at<float>(2, 4) = 200;  // 200 from entry 2: not < 200
  const collision::MemoryNeighbours nb = index.nearestTwo(q.ptr<float>(0), 1000.0);
  EXPECT_EQ(nb.d1, 40.0f);
  EXPECT_EQ(nb.d2, 40.0f);
  const std::vector<collision::MemoryMatch> matches = index.match(frameOf(q), 200.0, 0.8);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].feature, 1);
  EXPECT_EQ(matches[0].memory, 0);
  EXPECT_EQ(matches[0].distance, 0.0f);
  EXPECT_NEAR(matches[0].second_distance, 40.0f * std::sqrt(2.0f), 1e-4f);
  // A radius excludes what lies at or beyond it.
  const collision::MemoryNeighbours near = index.nearestTwo(q.ptr<float>(0), 40.0);
  EXPECT_EQ(near.first, -1);
  // Only the listed keypoints are matched.
  EXPECT_TRUE(index.match(frameOf(q), std::vector<int>{0, 2}, 200.0, 0.8).empty());
  EXPECT_THROW(index.match(frameOf(q), std::vector<int>{3}, 200.0, 0.8), std::invalid_argument);
  EXPECT_THROW(index.match(frameOf(q), 0.0, 0.8), std::invalid_argument);
  EXPECT_THROW(index.match(frameOf(q), 200.0, 1.5), std::invalid_argument);
}

TEST(MemoryIndex, AgreesWithBruteForceOnSiftDescriptors) {
  // Memory: 1000 SIFT descriptors of one texture and 300 of another; queries: all of the second texture's, so a
  // third of them have an exact counterpart and the rest only the unrelated kind.
  const cv::Mat a = siftDescriptors(11), b = siftDescriptors(12);
  ASSERT_GE(a.rows, 1000);
  ASSERT_GE(b.rows, 600);
  cv::Mat memory_rows = a.rowRange(0, 1000).clone();
  memory_rows.push_back(b.rowRange(0, 300));
  // Perturb the memorised copies a little (seeded), as a second view would.
  cv::RNG rng(7);
  cv::Mat noise(300, vision::kDescriptorSize, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 4.0);
  cv::Mat copies = memory_rows.rowRange(1000, 1300);
  cv::add(copies, noise, copies);
  const collision::CollisionFeatureMemory memory = memoryOf(memory_rows);
  const collision::MemoryIndex index(memory);
  for (const auto& [distance, ratio] : {std::pair{200.0, 0.8}, std::pair{300.0, 0.9}, std::pair{120.0, 1.0}}) {
    SCOPED_TRACE("match_distance " + std::to_string(distance) + ", ratio " + std::to_string(ratio));
    const std::vector<collision::MemoryMatch> ours = index.match(frameOf(b), distance, ratio);
    expectSameMatches(ours, bruteForce(b, memory_rows, distance, ratio));
    if (distance == 200.0) {
      EXPECT_GE(ours.size(), 250u);  // the perturbed copies are found
    }
  }
}

TEST(MemoryIndex, AgreesWithBruteForceOnASmallMemory) {
  // Below the size where the bound is used: a plain scan.
  cv::RNG rng(3);
  cv::Mat memory_rows(20, vision::kDescriptorSize, CV_32F), queries(50, vision::kDescriptorSize, CV_32F);
  rng.fill(memory_rows, cv::RNG::UNIFORM, 0.0, 30.0);
  rng.fill(queries, cv::RNG::UNIFORM, 0.0, 30.0);
  cv::Mat near = queries.rowRange(0, 20);  // the memory shifted by 0.5 in every dimension
  cv::add(memory_rows, cv::Scalar(0.5), near);
  const collision::CollisionFeatureMemory memory = memoryOf(memory_rows);
  expectSameMatches(collision::MemoryIndex(memory).match(frameOf(queries), 150.0, 0.8),
                    bruteForce(queries, memory_rows, 150.0, 0.8));
}

TEST(MemoryIndex, NoticesAChangedMemory) {
  cv::Mat m = cv::Mat::zeros(1, vision::kDescriptorSize, CV_32F);
  m.at<float>(0, 0) = 200;
  collision::CollisionFeatureMemory memory = memoryOf(m);
  const collision::MemoryIndex index(memory);
  EXPECT_TRUE(index.isCurrent(memory));
  collision::CollisionFeature f;
  f.descriptor[5] = 200.0f;
  memory.add(f);
  EXPECT_FALSE(index.isCurrent(memory));
}

TEST(MemoryIndex, AgreesWithBruteForceOnARankDeficientMemory) {
  // 100 entries spanning 3 dimensions only (PCA's other axes are then arbitrary), and 20 exact duplicates.
  cv::RNG rng(5);
  cv::Mat memory_rows = cv::Mat::zeros(120, vision::kDescriptorSize, CV_32F);
  for (int j = 0; j < 100; ++j) {
    memory_rows.at<float>(j, 3) = static_cast<float>(rng.uniform(0.0, 300.0));
    memory_rows.at<float>(j, 40) = static_cast<float>(rng.uniform(0.0, 300.0));
    memory_rows.at<float>(j, 90) = static_cast<float>(rng.uniform(0.0, 300.0));
  }
  memory_rows.rowRange(0, 20).copyTo(memory_rows.rowRange(100, 120));
  cv::Mat queries(200, vision::kDescriptorSize, CV_32F);
  rng.fill(queries, cv::RNG::UNIFORM, 0.0, 20.0);
  cv::Mat near = queries.rowRange(0, 100);
  cv::add(near, memory_rows.rowRange(0, 100), near);
  const collision::CollisionFeatureMemory memory = memoryOf(memory_rows);
  for (double ratio : {0.8, 1.0}) {
    const std::vector<collision::MemoryMatch> ours =
        collision::MemoryIndex(memory).match(frameOf(queries), 250.0, ratio);
    expectSameMatches(ours, bruteForce(queries, memory_rows, 250.0, ratio));
    if (ratio == 1.0) {
      EXPECT_GE(ours.size(), 50u);
    }
  }
}
