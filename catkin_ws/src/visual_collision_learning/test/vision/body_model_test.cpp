#include "visual_collision_learning/vision/body_model.h"

#include "visual_collision_learning/vision/body_model_learner.h"
#include "visual_collision_learning/vision/config_error.h"
#include "../support/config_test_support.h"
#include "../support/model_file_test_support.h"

#include <gtest/gtest.h>
#include <sys/time.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace vision = visual_collision_learning::vision;
namespace support = visual_collision_learning::test_support;
namespace vcl_testing = visual_collision_learning::testing;

namespace {

using Descriptor = std::array<float, vision::kDescriptorSize>;

constexpr double kDeg = M_PI / 180.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

vision::Similarity2d similarity(double scale, double theta_deg, double tx, double ty) {
  vision::Similarity2d s;
  s.scale = scale;
  s.theta = theta_deg * kDeg;
  s.t = cv::Point2d(tx, ty);
  return s;
}

/// The rigid motion that turns a part by theta_deg about its centre c, then moves it by d.
vision::Similarity2d aboutCentre(const cv::Point2d& c, double theta_deg, const cv::Point2d& d) {
  vision::Similarity2d s = similarity(1.0, theta_deg, 0.0, 0.0);
  s.t = c + d - s.apply(c);
  return s;
}

double distance(const cv::Point2d& a, const cv::Point2d& b) { return cv::norm(a - b); }

double wrap360(double deg) {
  deg = std::fmod(deg, 360.0);
  return deg < 0 ? deg + 360.0 : deg;
}

/// A SIFT-like descriptor: 128 non-negative values (cubes of uniforms: mostly small, a few large, like gradient
/// histograms) scaled to OpenCV's norm of 512. Two of them are ~540 apart, far beyond max_descriptor_distance (300).
Descriptor randomDescriptor(cv::RNG& rng) {
  Descriptor d;
  double norm2 = 0;
  for (float& v : d) {
    const double u = rng.uniform(0.0, 1.0);
    v = static_cast<float>(u * u * u);
    norm2 += static_cast<double>(v) * v;
  }
  const double k = 512.0 / std::sqrt(norm2);
  for (float& v : d) v = static_cast<float>(v * k);
  return d;
}

double l2(const Descriptor& a, const Descriptor& b) {
  double s = 0;
  for (std::size_t c = 0; c < a.size(); ++c)
    s += (static_cast<double>(a[c]) - b[c]) * (static_cast<double>(a[c]) - b[c]);
  return std::sqrt(s);
}

/// n features of a part, uniformly in the box centre +- (half_width, half_height), any SIFT orientation.
std::vector<vision::BodyModelEntry> randomPart(cv::RNG& rng, int n, const cv::Point2d& centre, double half_width,
                                               double half_height) {
  std::vector<vision::BodyModelEntry> part(static_cast<std::size_t>(n));
  for (vision::BodyModelEntry& e : part) {
    e.position = centre + cv::Point2d(rng.uniform(-half_width, half_width), rng.uniform(-half_height, half_height));
    e.angle_deg = rng.uniform(0.0, 360.0);
    e.size = rng.uniform(2.0, 12.0);
    e.descriptor = randomDescriptor(rng);
  }
  return part;
}

/// Where feature e of the part is seen when the part is moved by T: at T(position), its orientation turned by theta
/// (OpenCV's SIFT orientation turns with the image content, in image coordinates, by the similarity's theta).
vision::Keypoint seenAt(const vision::BodyModelEntry& e, const vision::Similarity2d& T) {
  const cv::Point2d p = T.apply(e.position);
  vision::Keypoint k;
  k.x = static_cast<float>(p.x);
  k.y = static_cast<float>(p.y);
  k.angle = static_cast<float>(wrap360(e.angle_deg + T.theta / kDeg));
  k.size = static_cast<float>(e.size * T.scale);
  k.response = 0.02f;
  return k;
}

/// Moves each feature of the part by < 0.001 px so that T(position) lies on the 1/1024 px grid, which a float
/// Keypoint stores exactly (up to 8192 px): the frame is then exactly T of the part, and a noiseless fit can be checked
/// to 1e-6 px. (Not by casting to float and back: GCC 12.2's -O3 SLP vectorizer folds that round trip away here.)
void snapTo(std::vector<vision::BodyModelEntry>& part, const vision::Similarity2d& T) {
  const vision::Similarity2d back = T.inverse();
  for (vision::BodyModelEntry& e : part) {
    const cv::Point2d q = T.apply(e.position);
    e.position = back.apply(cv::Point2d(std::round(q.x * 1024.0) / 1024.0, std::round(q.y * 1024.0) / 1024.0));
  }
}

/// One keypoint to put in a frame; tag names what it is (a part feature's index, or -1 for background).
struct Item {
  vision::Keypoint keypoint;
  Descriptor descriptor;
  int tag = -1;
};

struct Frame {
  vision::FeatureSet set;
  std::vector<int> tags;  ///< of each keypoint
  /// Frame index of the keypoint tagged `tag`, -1 when there is none.
  int indexOf(int tag) const {
    const auto it = std::find(tags.begin(), tags.end(), tag);
    return it == tags.end() ? -1 : static_cast<int>(it - tags.begin());
  }
};

/// The items in a random order (Fisher-Yates on the seeded RNG), so that frame indices are not part indices.
Frame shuffled(std::vector<Item> items, cv::RNG& rng) {
  for (int i = static_cast<int>(items.size()) - 1; i > 0; --i) std::swap(items[i], items[rng.uniform(0, i + 1)]);
  Frame f;
  if (items.empty()) return f;
  f.set.descriptors = cv::Mat(static_cast<int>(items.size()), vision::kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < items.size(); ++i) {
    f.set.keypoints.push_back(items[i].keypoint);
    std::copy(items[i].descriptor.begin(), items[i].descriptor.end(),
              f.set.descriptors.ptr<float>(static_cast<int>(i)));
    f.tags.push_back(items[i].tag);
  }
  return f;
}

/// n keypoints anywhere in a 640 x 480 image, with descriptors of their own.
std::vector<Item> background(cv::RNG& rng, int n) {
  std::vector<Item> items(static_cast<std::size_t>(n));
  for (Item& it : items) {
    it.keypoint.x = static_cast<float>(rng.uniform(0.0, 640.0));
    it.keypoint.y = static_cast<float>(rng.uniform(0.0, 480.0));
    it.keypoint.angle = static_cast<float>(rng.uniform(0.0, 360.0));
    it.keypoint.size = static_cast<float>(rng.uniform(2.0, 12.0));
    it.descriptor = randomDescriptor(rng);
  }
  return items;
}

/// The part moved by T, tagged by feature index, with Gaussian position noise (sigma_px per axis) and uniform
/// orientation noise (+- angle_noise_deg).
std::vector<Item> partSeenAt(const std::vector<vision::BodyModelEntry>& part, const vision::Similarity2d& T,
                             cv::RNG& rng, double sigma_px = 0.0, double angle_noise_deg = 0.0) {
  std::vector<Item> items;
  for (std::size_t i = 0; i < part.size(); ++i) {
    Item it;
    it.keypoint = seenAt(part[i], T);
    if (sigma_px > 0) {
      it.keypoint.x += static_cast<float>(rng.gaussian(sigma_px));
      it.keypoint.y += static_cast<float>(rng.gaussian(sigma_px));
    }
    if (angle_noise_deg > 0) {
      it.keypoint.angle =
          static_cast<float>(wrap360(it.keypoint.angle + rng.uniform(-angle_noise_deg, angle_noise_deg)));
    }
    it.descriptor = part[i].descriptor;
    it.tag = static_cast<int>(i);
    items.push_back(it);
  }
  return items;
}

/// k of 0..n-1, chosen at random, ascending.
std::vector<int> randomSubset(cv::RNG& rng, int n, int k) {
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
  for (int i = 0; i < k; ++i)
    std::swap(all[static_cast<std::size_t>(i)], all[static_cast<std::size_t>(rng.uniform(i, n))]);
  all.resize(static_cast<std::size_t>(k));
  std::sort(all.begin(), all.end());
  return all;
}

std::vector<Item> onlyTags(const std::vector<Item>& items, const std::vector<int>& tags) {
  std::vector<Item> kept;
  for (const Item& it : items) {
    if (std::find(tags.begin(), tags.end(), it.tag) != tags.end()) kept.push_back(it);
  }
  return kept;
}

std::vector<Item> concat(std::vector<Item> a, const std::vector<Item>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// Frame indices of the keypoints with these tags (those present), ascending.
std::vector<int> indicesOfTags(const Frame& f, const std::vector<int>& tags) {
  std::vector<int> out;
  for (int tag : tags) {
    const int i = f.indexOf(tag);
    if (i >= 0) out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> range(int n) {
  std::vector<int> r(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) r[static_cast<std::size_t>(i)] = i;
  return r;
}

template <typename T>
bool sameBits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

}  // namespace

// ------------------------------------------------------------------------------------------ Similarity2d, fitting

TEST(Similarity2d, ApplyAndInverseHandWorked) {
  // T(x) = 2 R(90 deg) x + (1, 2): (1, 0) -> 2 (0, 1) + (1, 2) = (1, 4).
  const vision::Similarity2d T = similarity(2.0, 90.0, 1.0, 2.0);
  const cv::Point2d p = T.apply(cv::Point2d(1.0, 0.0));
  EXPECT_NEAR(p.x, 1.0, 1e-15);
  EXPECT_NEAR(p.y, 4.0, 1e-15);
  // T^-1(x) = 0.5 R(-90 deg) x - 0.5 R(-90 deg) (1, 2) = 0.5 R(-90 deg) x + (-1, 0.5).
  const vision::Similarity2d inv = T.inverse();
  EXPECT_DOUBLE_EQ(inv.scale, 0.5);
  EXPECT_DOUBLE_EQ(inv.theta, -M_PI / 2);
  EXPECT_NEAR(inv.t.x, -1.0, 1e-15);
  EXPECT_NEAR(inv.t.y, 0.5, 1e-15);
  const cv::Point2d back = inv.apply(cv::Point2d(1.0, 4.0));
  EXPECT_NEAR(back.x, 1.0, 1e-15);
  EXPECT_NEAR(back.y, 0.0, 1e-15);
}

TEST(Similarity2d, InverseRoundTrips) {
  const vision::Similarity2d T = similarity(1.37, -123.0, 417.25, -88.5);
  const vision::Similarity2d inv = T.inverse();
  for (const cv::Point2d& p : {cv::Point2d(0, 0), cv::Point2d(320.5, 240.25), cv::Point2d(-1000, 7)}) {
    EXPECT_LT(distance(inv.apply(T.apply(p)), p), 1e-11);
    EXPECT_LT(distance(T.apply(inv.apply(p)), p), 1e-11);
  }
  const vision::Similarity2d twice = inv.inverse();
  EXPECT_NEAR(twice.scale, T.scale, 1e-15);
  EXPECT_NEAR(twice.theta, T.theta, 1e-15);
  EXPECT_LT(distance(twice.t, T.t), 1e-12);
}

TEST(FitSimilarity, TwoPointsHandWorked) {
  // Centred: u = (-0.5, 0), (0.5, 0); w = (0, -1), (0, 1). sum conj(u) w = i, sum |u|^2 = 0.5: c = 2i, i.e. scale 2,
  // theta 90 deg; t = mean(to) - c mean(from) = (1 + 3i) - 2i * 0.5 = (1, 2).
  vision::Similarity2d s;
  ASSERT_TRUE(vision::fitSimilarity({{0, 0}, {1, 0}}, {{1, 2}, {1, 4}}, s));
  EXPECT_NEAR(s.scale, 2.0, 1e-15);
  EXPECT_NEAR(s.theta, M_PI / 2, 1e-15);
  EXPECT_NEAR(s.t.x, 1.0, 1e-15);
  EXPECT_NEAR(s.t.y, 2.0, 1e-15);
}

TEST(FitSimilarity, RecoversAKnownSimilarityFromNoiselessPoints) {
  cv::RNG rng(7);
  for (const vision::Similarity2d& T :
       {similarity(1.0, 35.0, 60.0, -25.0), similarity(0.8, -170.0, -3.5, 900.0), similarity(2.5, 179.0, 0.0, 0.0)}) {
    std::vector<cv::Point2d> from, to;
    for (int k = 0; k < 7; ++k) {
      from.emplace_back(rng.uniform(-300.0, 300.0), rng.uniform(-200.0, 200.0));
      to.push_back(T.apply(from.back()));
    }
    vision::Similarity2d s;
    ASSERT_TRUE(vision::fitSimilarity(from, to, s));
    EXPECT_NEAR(s.scale, T.scale, 1e-12);
    EXPECT_NEAR(s.theta, T.theta, 1e-12);
    EXPECT_LT(distance(s.t, T.t), 1e-9);
  }
}

TEST(FitSimilarity, RefusesTooFewMismatchedOrCoincidentPoints) {
  vision::Similarity2d s;
  EXPECT_FALSE(vision::fitSimilarity({}, {}, s));
  EXPECT_FALSE(vision::fitSimilarity({{1, 2}}, {{3, 4}}, s)) << "one point fixes no rotation or scale";
  EXPECT_FALSE(vision::fitSimilarity({{1, 2}, {3, 4}}, {{1, 2}}, s)) << "sizes differ";
  EXPECT_FALSE(vision::fitSimilarity({{5, 5}, {5, 5}, {5, 5}}, {{0, 0}, {1, 0}, {0, 1}}, s)) << "from coincide";
  EXPECT_FALSE(vision::fitSimilarity({{0, 0}, {1, 0}, {0, 1}}, {{7, 7}, {7, 7}, {7, 7}}, s)) << "to coincide";
  EXPECT_TRUE(vision::fitSimilarity({{5, 5}, {5, 6}}, {{0, 0}, {1, 0}}, s)) << "two distinct points suffice";
}

// ------------------------------------------------------------------------------------------------- localization

namespace {

/// A part of 40 features in a 120 x 80 px box around its reference point (200, 150), 300 background features, and
/// the motion T = rotate by 35 deg, then translate by (60, -25): T(200, 150) = (137.794, 212.588).
class BodyModelLocalize : public ::testing::Test {
 protected:
  BodyModelLocalize() : rng_(20240611) {
    part_ = randomPart(rng_, 40, kReference, 60.0, 40.0);
    snapTo(part_, T_);
    background_ = background(rng_, 300);
    model_ = vision::BodyModel(part_, kReference, 50.0);
  }

  Frame frameOf(const std::vector<Item>& part_items) { return shuffled(concat(part_items, background_), rng_); }

  const cv::Point2d kReference{200.0, 150.0};
  const vision::Similarity2d T_ = similarity(1.0, 35.0, 60.0, -25.0);
  cv::RNG rng_;
  std::vector<vision::BodyModelEntry> part_;
  std::vector<Item> background_;
  vision::BodyModel model_;
};

}  // namespace

TEST_F(BodyModelLocalize, FixtureDescriptorsAreFarApart) {
  // The premise of the tests below: no two descriptors (part or background) are within max_descriptor_distance
  // (300), so a part feature matches only itself and a lost one matches nothing.
  std::vector<Descriptor> all;
  for (const auto& e : part_) all.push_back(e.descriptor);
  for (const auto& b : background_) all.push_back(b.descriptor);
  double closest = kInf;
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) closest = std::min(closest, l2(all[i], all[j]));
  }
  EXPECT_GT(closest, 400.0);
}

TEST_F(BodyModelLocalize, NoiselessFrameGivesTheMovedReferenceExactly) {
  const Frame f = frameOf(partSeenAt(part_, T_, rng_));
  const vision::BodyLocalization l = model_.localize(f.set);
  ASSERT_TRUE(l.found) << l.reason;
  EXPECT_TRUE(l.reason.empty()) << l.reason;
  EXPECT_NEAR(l.position.x, 137.79394340514142, 1e-6);  // 200 cos 35 - 150 sin 35 + 60
  EXPECT_NEAR(l.position.y, 212.58809391355800, 1e-6);  // 200 sin 35 + 150 cos 35 - 25
  EXPECT_LT(distance(l.position, T_.apply(kReference)), 1e-6);
  EXPECT_NEAR(l.rotation_rad, 35.0 * kDeg, 1e-9);
  EXPECT_NEAR(l.scale, 1.0, 1e-9);
  EXPECT_EQ(l.votes, 40);
  EXPECT_EQ(l.inliers, 40);
  EXPECT_EQ(l.inlier_indices, indicesOfTags(f, range(40))) << "exactly the part's keypoints, ascending";
  EXPECT_DOUBLE_EQ(l.confidence, 40.0 / 50.0);
}

TEST_F(BodyModelLocalize, PositionAndOrientationNoiseCostLessThanHalfAPixel) {
  for (int trial = 0; trial < 5; ++trial) {
    const vision::Similarity2d T = aboutCentre(kReference, -50.0 + 25.0 * trial, cv::Point2d(30.0 * trial, -40.0));
    const Frame f = frameOf(partSeenAt(part_, T, rng_, 0.5, 10.0));
    const vision::BodyLocalization l = model_.localize(f.set);
    ASSERT_TRUE(l.found) << "trial " << trial << ": " << l.reason;
    EXPECT_LT(distance(l.position, T.apply(kReference)), 0.5) << "trial " << trial;
    EXPECT_NEAR(l.rotation_rad, T.theta, 1.0 * kDeg) << "trial " << trial;
    EXPECT_NEAR(l.scale, 1.0, 0.01) << "trial " << trial;
    EXPECT_EQ(l.inliers, 40) << "0.5 px noise is well inside inlier_px = 3; trial " << trial;
  }
}

TEST_F(BodyModelLocalize, SixtyPercentOfThePartLostStillFindsIt) {
  const std::vector<int> kept = randomSubset(rng_, 40, 16);
  const Frame exact = frameOf(onlyTags(partSeenAt(part_, T_, rng_), kept));
  const vision::BodyLocalization l = model_.localize(exact.set);
  ASSERT_TRUE(l.found) << l.reason;
  EXPECT_LT(distance(l.position, T_.apply(kReference)), 1e-6);
  EXPECT_EQ(l.votes, 16) << "a lost feature matches nothing in the background";
  EXPECT_EQ(l.inliers, 16);
  EXPECT_EQ(l.inlier_indices, indicesOfTags(exact, kept));
  EXPECT_DOUBLE_EQ(l.confidence, 16.0 / 50.0);

  const Frame noisy = frameOf(onlyTags(partSeenAt(part_, T_, rng_, 0.5, 10.0), kept));
  const vision::BodyLocalization n = model_.localize(noisy.set);
  ASSERT_TRUE(n.found) << n.reason;
  EXPECT_LT(distance(n.position, T_.apply(kReference)), 0.5);
}

TEST_F(BodyModelLocalize, MismatchesAreOutvotedAndNotInliers) {
  // 12 of the 40 part descriptors seen at wrong places: each is a match that votes for a wrong reference point.
  std::vector<Item> items = partSeenAt(part_, T_, rng_);
  const std::vector<int> wrong = randomSubset(rng_, 40, 12);
  std::vector<int> right;
  for (Item& it : items) {
    if (std::binary_search(wrong.begin(), wrong.end(), it.tag)) {
      it.keypoint.x = static_cast<float>(rng_.uniform(0.0, 640.0));
      it.keypoint.y = static_cast<float>(rng_.uniform(0.0, 480.0));
      it.keypoint.angle = static_cast<float>(rng_.uniform(0.0, 360.0));
    } else {
      right.push_back(it.tag);
    }
  }
  const Frame f = frameOf(items);
  const vision::BodyLocalization l = model_.localize(f.set);
  ASSERT_TRUE(l.found) << l.reason;
  EXPECT_LT(distance(l.position, T_.apply(kReference)), 1e-6);
  EXPECT_EQ(l.votes, 40) << "the mismatches do vote";
  EXPECT_EQ(l.inliers, 28);
  EXPECT_EQ(l.inlier_indices, indicesOfTags(f, right));
  for (int tag : wrong) {
    EXPECT_FALSE(std::binary_search(l.inlier_indices.begin(), l.inlier_indices.end(), f.indexOf(tag))) << tag;
  }
}

TEST_F(BodyModelLocalize, ASmallerCoherentGroupOfMismatchesLosesTheVote) {
  // 12 features moved together by another rigid motion vote unanimously for another place; the 28 outvote them.
  const vision::Similarity2d other = aboutCentre(kReference, 120.0, cv::Point2d(150.0, 90.0));
  const std::vector<int> moved = randomSubset(rng_, 40, 12);
  std::vector<int> right;
  for (int i = 0; i < 40; ++i) {
    if (!std::binary_search(moved.begin(), moved.end(), i)) right.push_back(i);
  }
  const Frame f =
      frameOf(concat(onlyTags(partSeenAt(part_, T_, rng_), right), onlyTags(partSeenAt(part_, other, rng_), moved)));
  const vision::BodyLocalization l = model_.localize(f.set);
  ASSERT_TRUE(l.found) << l.reason;
  EXPECT_LT(distance(l.position, T_.apply(kReference)), 1e-6);
  EXPECT_EQ(l.inliers, 28);
  EXPECT_EQ(l.inlier_indices, indicesOfTags(f, right));

  // With the majority swapped, the other place wins.
  const Frame g =
      frameOf(concat(onlyTags(partSeenAt(part_, T_, rng_), moved), onlyTags(partSeenAt(part_, other, rng_), right)));
  const vision::BodyLocalization m = model_.localize(g.set);
  ASSERT_TRUE(m.found) << m.reason;
  EXPECT_LT(distance(m.position, other.apply(kReference)), 1e-3);
  EXPECT_EQ(m.inliers, 28);
}

TEST_F(BodyModelLocalize, FewerAgreeingVotesThanMinVotesIsNotFound) {
  const std::vector<Item> all = partSeenAt(part_, T_, rng_);
  const vision::BodyLocalization three = model_.localize(frameOf(onlyTags(all, {3, 17, 29})).set);
  EXPECT_FALSE(three.found);
  EXPECT_EQ(three.reason, "only 3 of 3 votes agree (need 4)");
  EXPECT_EQ(three.votes, 3);
  EXPECT_EQ(three.inliers, 0);
  EXPECT_TRUE(three.inlier_indices.empty());
  EXPECT_EQ(three.confidence, 0.0);

  const Frame four = frameOf(onlyTags(all, {3, 17, 29, 35}));
  const vision::BodyLocalization l = model_.localize(four.set);
  ASSERT_TRUE(l.found) << "min_votes = 4 is enough: " << l.reason;
  EXPECT_EQ(l.inliers, 4);
  EXPECT_LT(distance(l.position, T_.apply(kReference)), 1e-6);

  vision::BodyLocalizationParams p;
  p.min_votes = 5;
  model_.setParams(p);
  const vision::BodyLocalization five = model_.localize(four.set);
  EXPECT_FALSE(five.found);
  EXPECT_EQ(five.reason, "only 4 of 4 votes agree (need 5)");

  const vision::BodyLocalization none = model_.localize(frameOf({}).set);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.reason, "only 0 of 0 votes agree (need 5)") << "the background matches nothing";
  EXPECT_EQ(none.votes, 0);
}

TEST_F(BodyModelLocalize, EmptyOrMalformedFramesAndAnEmptyModelAreNotFoundWithAReason) {
  vision::BodyLocalization l;
  ASSERT_NO_THROW(l = model_.localize(vision::FeatureSet()));
  EXPECT_FALSE(l.found);
  EXPECT_EQ(l.reason, "no keypoints in the frame");

  const Frame good = frameOf(partSeenAt(part_, T_, rng_));
  vision::FeatureSet rows = good.set;
  rows.descriptors = good.set.descriptors.rowRange(0, good.set.descriptors.rows - 1).clone();
  ASSERT_NO_THROW(l = model_.localize(rows));
  EXPECT_FALSE(l.found);
  EXPECT_EQ(l.reason.rfind("malformed frame: ", 0), 0u) << l.reason;
  EXPECT_NE(l.reason.find("descriptor rows (339)"), std::string::npos) << l.reason;

  vision::FeatureSet narrow = good.set;
  narrow.descriptors = good.set.descriptors.colRange(0, 64).clone();
  ASSERT_NO_THROW(l = model_.localize(narrow));
  EXPECT_FALSE(l.found);
  EXPECT_EQ(l.reason.rfind("malformed frame: ", 0), 0u) << l.reason;

  vision::FeatureSet doubles = good.set;
  good.set.descriptors.convertTo(doubles.descriptors, CV_64F);
  ASSERT_NO_THROW(l = model_.localize(doubles));
  EXPECT_FALSE(l.found);
  EXPECT_EQ(l.reason.rfind("malformed frame: ", 0), 0u) << l.reason;

  vision::FeatureSet nan_point = good.set;
  nan_point.keypoints[5].x = std::numeric_limits<float>::quiet_NaN();
  ASSERT_NO_THROW(l = model_.localize(nan_point));
  EXPECT_FALSE(l.found);
  EXPECT_EQ(l.reason.rfind("malformed frame: ", 0), 0u) << l.reason;

  const vision::BodyModel empty;
  EXPECT_TRUE(empty.empty());
  ASSERT_NO_THROW(l = empty.localize(good.set));
  EXPECT_FALSE(l.found);
  EXPECT_EQ(l.reason, "the body model is empty");

  EXPECT_TRUE(model_.localize(good.set).found) << "the same frame, well formed, is found";
}

TEST_F(BodyModelLocalize, ScaleChangeBeyondMaxScaleChangeIsRefused) {
  // Within the limit (1.3): found, at the scaled reference.
  const vision::Similarity2d within = similarity(1.2, 35.0, 60.0, -25.0);
  const vision::BodyLocalization ok = model_.localize(frameOf(partSeenAt(part_, within, rng_)).set);
  ASSERT_TRUE(ok.found) << ok.reason;
  EXPECT_NEAR(ok.scale, 1.2, 1e-6);
  EXPECT_LT(distance(ok.position, within.apply(kReference)), 1e-3);

  for (const double scale : {1.5, 1.0 / 1.5}) {
    const vision::Similarity2d T = similarity(scale, 35.0, 60.0, -25.0);
    const Frame f = frameOf(partSeenAt(part_, T, rng_));
    model_.setParams(vision::BodyLocalizationParams());
    const vision::BodyLocalization refused = model_.localize(f.set);
    EXPECT_FALSE(refused.found) << "scale " << scale;
    EXPECT_NE(refused.reason.find("scales the part by " + std::to_string(scale) + " (limit 1.300000)"),
              std::string::npos)
        << refused.reason;

    vision::BodyLocalizationParams wide;
    wide.max_scale_change = 2.0;
    model_.setParams(wide);
    const vision::BodyLocalization found = model_.localize(f.set);
    ASSERT_TRUE(found.found) << "scale " << scale << " with max_scale_change 2: " << found.reason;
    EXPECT_NEAR(found.scale, scale, 1e-6);
    EXPECT_LT(distance(found.position, T.apply(kReference)), 1e-3);
    EXPECT_EQ(found.inliers, 40);
  }
}

TEST_F(BodyModelLocalize, ConfidenceIsInliersOverTypicalInliersClippedToOne) {
  const Frame f = frameOf(partSeenAt(part_, T_, rng_));
  for (const auto& [typical, expected] :
       std::vector<std::pair<double, double>>{{50.0, 0.8}, {40.0, 1.0}, {20.0, 1.0}, {1.0, 1.0}, {64.0, 0.625}}) {
    const vision::BodyModel model(part_, kReference, typical);
    const vision::BodyLocalization l = model.localize(f.set);
    ASSERT_TRUE(l.found) << l.reason;
    EXPECT_DOUBLE_EQ(l.confidence, expected) << "typical_inliers " << typical;
  }
}

namespace {

/// Kills this process with SIGVTALRM after ms milliseconds of its own CPU time (a busy machine does not count), so
/// that a statement that hangs fails its death test. make sanitize runs slower and scales ms by VCL_TIME_SCALE.
void killAfterMs(int ms) {
  if (const char* scale = std::getenv("VCL_TIME_SCALE")) ms = static_cast<int>(ms * std::max(1.0, std::atof(scale)));
  itimerval timer{};
  timer.it_value.tv_sec = ms / 1000;
  timer.it_value.tv_usec = (ms % 1000) * 1000;
  setitimer(ITIMER_VIRTUAL, &timer, nullptr);
}

}  // namespace

// wrapAngle() once subtracted 2 pi in a loop, which never ends for an infinite angle or one so large that 2 pi is below
// its ulp (|a| > ~1e16 rad): a frame keypoint with an infinite orientation (FeatureSet::validationError checks positions
// only) or a model entry with a huge but finite angle_deg made localize() hang. Each call runs in a child process that a
// 250 ms timer kills if it hangs.
TEST(BodyModelDeathTest, LocalizeReturnsForInfiniteOrHugeOrientations) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  cv::RNG rng(5);
  const cv::Point2d reference(200.0, 150.0);
  std::vector<vision::BodyModelEntry> part = randomPart(rng, 10, reference, 60.0, 40.0);
  const vision::Similarity2d T = similarity(1.0, 35.0, 60.0, -25.0);
  Frame f = shuffled(partSeenAt(part, T, rng), rng);
  ASSERT_TRUE(vision::BodyModel(part, reference, 10.0).localize(f.set).found) << "found while the angles are sane";

  f.set.keypoints[static_cast<std::size_t>(f.indexOf(3))].angle = std::numeric_limits<float>::infinity();
  const vision::BodyModel model(part, reference, 10.0);
  EXPECT_EXIT(
      {
        killAfterMs(250);
        (void)model.localize(f.set);
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "")
      << "localize() hangs on a keypoint with an infinite orientation";

  part[7].angle_deg = 1e300;
  const vision::BodyModel huge(part, reference, 10.0);
  const Frame g = shuffled(partSeenAt(part, similarity(1.0, 0.0, 0.0, 0.0), rng), rng);
  EXPECT_EXIT(
      {
        killAfterMs(250);
        (void)huge.localize(g.set);
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "")
      << "localize() hangs on a model entry with angle_deg = 1e300";
}

// ---------------------------------------------------------------------------------------- construction, params

TEST(BodyModel, ConstructionRefusesNoEntriesAndNonFiniteValues) {
  vision::BodyModelEntry good;
  good.position = cv::Point2d(1, 2);
  good.angle_deg = 30;
  good.size = 4;
  good.descriptor.fill(1.0f);
  const cv::Point2d ref(0, 0);
  EXPECT_NO_THROW(vision::BodyModel({good}, ref, 1.0));
  EXPECT_THROW(vision::BodyModel({}, ref, 1.0), std::invalid_argument);

  auto with = [&](auto edit) {
    std::vector<vision::BodyModelEntry> entries(3, good);
    edit(entries[1]);
    return entries;
  };
  EXPECT_THROW(vision::BodyModel(with([](auto& e) { e.position.x = kNaN; }), ref, 1.0), std::invalid_argument);
  EXPECT_THROW(vision::BodyModel(with([](auto& e) { e.position.y = -kInf; }), ref, 1.0), std::invalid_argument);
  EXPECT_THROW(vision::BodyModel(with([](auto& e) { e.angle_deg = kInf; }), ref, 1.0), std::invalid_argument);
  EXPECT_THROW(vision::BodyModel(with([](auto& e) { e.size = kNaN; }), ref, 1.0), std::invalid_argument);
  EXPECT_THROW(
      vision::BodyModel(with([](auto& e) { e.descriptor[127] = std::numeric_limits<float>::quiet_NaN(); }), ref, 1.0),
      std::invalid_argument);
  EXPECT_THROW(
      vision::BodyModel(with([](auto& e) { e.descriptor[0] = std::numeric_limits<float>::infinity(); }), ref, 1.0),
      std::invalid_argument);
  EXPECT_THROW(vision::BodyModel(with([](auto& e) { e.support = 0; }), ref, 1.0), std::invalid_argument);
  EXPECT_THROW(vision::BodyModel({good}, cv::Point2d(kNaN, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(vision::BodyModel({good}, cv::Point2d(0, kInf), 1.0), std::invalid_argument);
  EXPECT_THROW(vision::BodyModel({good}, ref, 0.999), std::invalid_argument);
  EXPECT_THROW(vision::BodyModel({good}, ref, kNaN), std::invalid_argument);
  EXPECT_THROW(vision::BodyModel({good}, ref, kInf), std::invalid_argument);
  vision::BodyLocalizationParams bad;
  bad.ratio = 0;
  EXPECT_THROW(vision::BodyModel({good}, ref, 1.0, bad), vision::ConfigError);
}

TEST(BodyModel, KeepsWhatItWasGivenAndItsDescriptorMatrix) {
  cv::RNG rng(3);
  const std::vector<vision::BodyModelEntry> part = randomPart(rng, 5, cv::Point2d(10, 20), 5, 5);
  vision::BodyLocalizationParams p;
  p.inlier_px = 2.5;
  const vision::BodyModel model(part, cv::Point2d(10.5, 19.5), 3.0, p);
  EXPECT_FALSE(model.empty());
  EXPECT_EQ(model.size(), 5u);
  EXPECT_EQ(model.reference(), cv::Point2d(10.5, 19.5));
  EXPECT_EQ(model.typicalInliers(), 3.0);
  EXPECT_EQ(model.params().inlier_px, 2.5);
  const cv::Mat d = vision::descriptorMatrix(part);
  ASSERT_EQ(d.rows, 5);
  ASSERT_EQ(d.cols, vision::kDescriptorSize);
  ASSERT_EQ(d.type(), CV_32F);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(model.entries()[static_cast<std::size_t>(i)].position, part[static_cast<std::size_t>(i)].position);
    for (int c = 0; c < vision::kDescriptorSize; ++c) {
      ASSERT_EQ(d.at<float>(i, c), part[static_cast<std::size_t>(i)].descriptor[static_cast<std::size_t>(c)]);
    }
  }
  EXPECT_EQ(vision::descriptorMatrix({}).rows, 0);
}

TEST(BodyModel, SetParamsValidatesAndKeepsTheOldParamsOnError) {
  vision::BodyModelEntry e;
  vision::BodyModel model({e}, cv::Point2d(0, 0), 1.0);
  vision::BodyLocalizationParams p;
  p.vote_radius_px = 7.0;
  model.setParams(p);
  EXPECT_EQ(model.params().vote_radius_px, 7.0);
  vision::BodyLocalizationParams bad = p;
  bad.vote_radius_px = 8.0;
  bad.min_votes = 1;
  try {
    model.setParams(bad);
    FAIL() << "no exception";
  } catch (const vision::ConfigError& error) {
    EXPECT_EQ(error.parameter(), "localization.min_votes");
  }
  EXPECT_EQ(model.params().vote_radius_px, 7.0) << "a refused set leaves the params as they were";
  EXPECT_EQ(model.params().min_votes, 4);
}

TEST(BodyLocalizationParams, ValidationNamesTheField) {
  auto field = [](auto edit) {
    vision::BodyLocalizationParams p;
    edit(p);
    return vcl_testing::rejectedField(p);
  };
  using P = vision::BodyLocalizationParams;
  EXPECT_EQ(field([](P&) {}), "(accepted)");
  EXPECT_EQ(field([](P& p) { p.ratio = 0.0; }), "localization.ratio");
  EXPECT_EQ(field([](P& p) { p.ratio = 1.0001; }), "localization.ratio");
  EXPECT_EQ(field([](P& p) { p.ratio = kNaN; }), "localization.ratio");
  EXPECT_EQ(field([](P& p) { p.ratio = 1.0; }), "(accepted)");
  EXPECT_EQ(field([](P& p) { p.max_descriptor_distance = 0.0; }), "localization.max_descriptor_distance");
  EXPECT_EQ(field([](P& p) { p.max_descriptor_distance = kInf; }), "localization.max_descriptor_distance");
  EXPECT_EQ(field([](P& p) { p.vote_radius_px = 0.0; }), "localization.vote_radius_px");
  EXPECT_EQ(field([](P& p) { p.vote_radius_px = 1000.0; }), "localization.vote_radius_px");
  EXPECT_EQ(field([](P& p) { p.vote_radius_px = kNaN; }), "localization.vote_radius_px");
  EXPECT_EQ(field([](P& p) { p.vote_angle_deg = 0.0; }), "localization.vote_angle_deg");
  EXPECT_EQ(field([](P& p) { p.vote_angle_deg = 180.5; }), "localization.vote_angle_deg");
  EXPECT_EQ(field([](P& p) { p.vote_angle_deg = 180.0; }), "(accepted)");
  EXPECT_EQ(field([](P& p) { p.inlier_px = 0.0; }), "localization.inlier_px");
  EXPECT_EQ(field([](P& p) { p.inlier_px = 100.0; }), "localization.inlier_px");
  EXPECT_EQ(field([](P& p) { p.min_votes = 1; }), "localization.min_votes");
  EXPECT_EQ(field([](P& p) { p.min_votes = 1001; }), "localization.min_votes");
  EXPECT_EQ(field([](P& p) { p.min_votes = 2; }), "(accepted)");
  EXPECT_EQ(field([](P& p) { p.min_votes = 1000; }), "(accepted)");
  EXPECT_EQ(field([](P& p) { p.max_scale_change = 0.99; }), "localization.max_scale_change");
  EXPECT_EQ(field([](P& p) { p.max_scale_change = 10.0; }), "localization.max_scale_change");
  EXPECT_EQ(field([](P& p) { p.max_scale_change = kNaN; }), "localization.max_scale_change");
  EXPECT_EQ(field([](P& p) { p.max_scale_change = 1.0; }), "(accepted)");

  P p;
  p.ratio = 1.5;
  try {
    p.validate();
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_STREQ(e.what(), "localization.ratio: must be in (0, 1], got 1.5");
  }
}

// ------------------------------------------------------------------------------------------------------- files

namespace {

/// A model whose numbers a careless printer would not give back: thirds, -0, huge and tiny values, INT_MAX support.
vision::BodyModel awkwardModel() {
  std::vector<vision::BodyModelEntry> entries(4);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    vision::BodyModelEntry& e = entries[i];
    e.position = cv::Point2d(1.0 / 3.0 + static_cast<double>(i), -2.0 / 7.0 * static_cast<double>(i + 1));
    e.angle_deg = 359.99999999999994 - 10.0 * static_cast<double>(i);
    e.size = 1.0 / 7.0 + static_cast<double>(i);
    e.support = static_cast<int>(i) + 1;
    for (int c = 0; c < vision::kDescriptorSize; ++c) {
      e.descriptor[static_cast<std::size_t>(c)] = static_cast<float>(c) / 3.0f + static_cast<float>(i) * 0.1f;
    }
  }
  entries[1].position.x = -0.0;
  entries[2].position = cv::Point2d(1e300 / 3.0, 4.9e-324);
  entries[2].support = INT_MAX;
  entries[3].descriptor[5] = 1e-38f;
  entries[3].descriptor[6] = 3.4028235e38f;
  return vision::BodyModel(entries, cv::Point2d(1.0 / 3.0, -2.0 / 7.0), 37.0 / 3.0);
}

class BodyModelFile : public support::TemporaryFileTest {
 protected:
  BodyModelFile() : TemporaryFileTest("body_model_test", "model.yaml") {}

  /// Loading `bytes` throws a BodyModelFileError naming the file and containing `expected`; the file is unchanged.
  void expectRefused(const std::string& bytes, const std::string& expected) {
    support::expectRefusedAndUnchanged<vision::BodyModelFileError>(path_, bytes, expected, path_,
                                                                   [&] { vision::BodyModel::load(path_); });
  }
};

}  // namespace

TEST_F(BodyModelFile, RoundTripsBitForBit) {
  const vision::BodyModel model = awkwardModel();
  model.save(path_);
  vision::BodyLocalizationParams p;
  p.vote_radius_px = 9.0;
  const vision::BodyModel loaded = vision::BodyModel::load(path_, p);
  ASSERT_EQ(loaded.size(), model.size());
  for (std::size_t i = 0; i < model.size(); ++i) {
    const vision::BodyModelEntry& a = model.entries()[i];
    const vision::BodyModelEntry& b = loaded.entries()[i];
    EXPECT_TRUE(sameBits(a.position.x, b.position.x)) << i << ": " << a.position.x << " vs " << b.position.x;
    EXPECT_TRUE(sameBits(a.position.y, b.position.y)) << i << ": " << a.position.y << " vs " << b.position.y;
    EXPECT_TRUE(sameBits(a.angle_deg, b.angle_deg)) << i;
    EXPECT_TRUE(sameBits(a.size, b.size)) << i;
    EXPECT_EQ(a.support, b.support) << i;
    for (int c = 0; c < vision::kDescriptorSize; ++c) {
      ASSERT_TRUE(sameBits(a.descriptor[static_cast<std::size_t>(c)], b.descriptor[static_cast<std::size_t>(c)]))
          << i << ", " << c;
    }
  }
  EXPECT_TRUE(std::signbit(loaded.entries()[1].position.x)) << "-0 stays -0";
  EXPECT_EQ(loaded.entries()[2].support, INT_MAX);
  EXPECT_TRUE(sameBits(loaded.reference().x, model.reference().x));
  EXPECT_TRUE(sameBits(loaded.reference().y, model.reference().y));
  EXPECT_TRUE(sameBits(loaded.typicalInliers(), model.typicalInliers()));
  EXPECT_EQ(loaded.params().vote_radius_px, 9.0) << "the params come from the caller, not the file";

  const std::string first = support::readAll(path_);
  EXPECT_EQ(first.compare(first.size() - 35, 18, "checksum_fnv1a64: "), 0) << "ends in the checksum line";
  loaded.save(path_);
  EXPECT_EQ(support::readAll(path_), first) << "save(load(f)) == f";
}

TEST_F(BodyModelFile, ARealisticModelRoundTripsAndLocalizesTheSame) {
  cv::RNG rng(11);
  const std::vector<vision::BodyModelEntry> part = randomPart(rng, 40, cv::Point2d(200, 150), 60, 40);
  const vision::BodyModel model(part, cv::Point2d(200, 150), 31.0);
  model.save(path_);
  const vision::BodyModel loaded = vision::BodyModel::load(path_);
  const vision::Similarity2d T = similarity(1.0, -20.0, 15.0, 30.0);
  const Frame f = shuffled(concat(partSeenAt(part, T, rng), background(rng, 100)), rng);
  const vision::BodyLocalization a = model.localize(f.set), b = loaded.localize(f.set);
  ASSERT_TRUE(b.found) << b.reason;
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.inlier_indices, b.inlier_indices);
  EXPECT_EQ(b.confidence, 1.0);
}

TEST_F(BodyModelFile, ACorruptNumberIsRefusedByTheChecksum) {
  awkwardModel().save(path_);
  const std::string whole = support::readAll(path_);
  // One digit of the first entry's x (1/3 = 0.33333333333333331) changed: still a valid number, wrong bytes.
  const std::string digit = support::replaceOnce(whole, "{x: 0.333333", "{x: 0.333433");
  ASSERT_EQ(digit.size(), whole.size());
  expectRefused(digit, "checksum mismatch");
  // One digit of a descriptor value.
  expectRefused(support::replaceOnce(whole, ", 0.666666", ", 0.666766"), "checksum mismatch");
  // The reference and typical_inliers are covered too.
  expectRefused(support::replaceOnce(whole, "typical_inliers: 12.", "typical_inliers: 13."), "checksum mismatch");
  expectRefused(support::replaceOnce(whole, "reference: [0.3", "reference: [0.4"), "checksum mismatch");
}

TEST_F(BodyModelFile, TruncatedFilesAreRefused) {
  awkwardModel().save(path_);
  const std::string whole = support::readAll(path_);
  expectRefused(whole.substr(0, whole.size() / 2), "truncated");
  expectRefused(whole.substr(0, whole.size() - 1), "truncated");  // the checksum line loses its '\n'
  const std::size_t checksum_line = whole.rfind("checksum_fnv1a64: ");
  expectRefused(whole.substr(0, checksum_line), "truncated");
  expectRefused(whole.substr(0, whole.find("entries:\n") + 9), "truncated");
  expectRefused(whole.substr(0, whole.find("format:")), "truncated");
  expectRefused("", "empty file");
  // A whole entry line missing: the count no longer matches.
  const std::size_t second = whole.find("  - {", whole.find("  - {") + 1);
  const std::size_t third = whole.find("  - {", second + 1);
  expectRefused(whole.substr(0, second) + whole.substr(third), "wrong count");
}

TEST_F(BodyModelFile, AnotherFormatOrVersionIsRefused) {
  awkwardModel().save(path_);
  const std::string whole = support::readAll(path_);
  expectRefused(support::replaceOnce(whole, "format: vcl_body_model", "format: vcl_jacobian_grid"),
                "wrong format 'vcl_jacobian_grid', expected 'vcl_body_model'");
  expectRefused(support::replaceOnce(whole, "version: 2\n", "version: 3\n"), "unsupported format version 3");
  expectRefused(support::replaceOnce(whole, "version: 2\n", "version: 1\n"),
                "unsupported format version 1 (this build reads version 2)");
  expectRefused(support::replaceOnce(whole, "descriptor_size: 128", "descriptor_size: 64"),
                "descriptor size 64, expected 128");
  expectRefused("hello: world\n", "not a body model file");
}

TEST_F(BodyModelFile, TheImageSizeRoundTripsAndTellsAnotherCamera) {
  vision::BodyModel model = awkwardModel();
  EXPECT_EQ(model.imageSize(), cv::Size(0, 0));
  EXPECT_EQ(model.imageSizeMismatch(cv::Size(640, 480)), "") << "not known: nothing to compare";
  model.setImageSize(cv::Size(640, 480));
  model.save(path_);
  const vision::BodyModel loaded = vision::BodyModel::load(path_);
  EXPECT_EQ(loaded.imageSize(), cv::Size(640, 480));
  EXPECT_EQ(loaded.imageSizeMismatch(cv::Size(640, 480)), "");
  EXPECT_EQ(loaded.imageSizeMismatch(cv::Size(0, 0)), "");
  EXPECT_EQ(loaded.imageSizeMismatch(cv::Size(320, 240)), "for another camera: learnt on 640x480 images, these are 320x240");
  EXPECT_THROW(model.setImageSize(cv::Size(-1, 480)), std::invalid_argument);
  EXPECT_THROW(model.setImageSize(cv::Size(640, 0)), std::invalid_argument);
  EXPECT_THROW(model.setImageSize(cv::Size(200000, 480)), std::invalid_argument);
  EXPECT_EQ(model.imageSize(), cv::Size(640, 480)) << "a refused size changes nothing";
  const std::string whole = support::readAll(path_);
  EXPECT_NE(whole.find("\nimage_size: [640, 480]\n"), std::string::npos);
  expectRefused(support::replaceOnce(whole, "image_size: [640, 480]", "image_size: [640, 0]"), "image size 640x0 is out of range");
  expectRefused(support::replaceOnce(whole, "image_size: [640, 480]", "image_size: [640 480]"), "expected ', '");
}

TEST_F(BodyModelFile, OutOfRangeValuesAreRefused) {
  awkwardModel().save(path_);
  const std::string whole = support::readAll(path_);
  expectRefused(support::replaceOnce(whole, "support: 1,", "support: 0,"), "support must be >= 1");
  expectRefused(support::replaceOnce(whole, "typical_inliers: 12.", "typical_inliers: 0."),
                "typical_inliers must be >= 1");
  expectRefused(support::replaceOnce(whole, "count: 4", "count: 0"), "at least one entry");
  expectRefused(support::replaceOnce(whole, "count: 4", "count: 3"), "wrong count");
  expectRefused(support::replaceOnce(whole, "{x: 0.33333333333333331", "{x: nan"), "non-finite value 'nan'");
  expectRefused(support::replaceOnce(whole, "{x: 0.33333333333333331", "{x: zero"), "'zero' is not a number");
}

TEST_F(BodyModelFile, AMissingFileIsRefusedAndBadParamsBeforeReading) {
  try {
    vision::BodyModel::load(path_);
    FAIL() << "no exception";
  } catch (const vision::BodyModelFileError& e) {
    EXPECT_EQ(e.path(), path_);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  awkwardModel().save(path_);
  vision::BodyLocalizationParams bad;
  bad.inlier_px = -1;
  try {
    vision::BodyModel::load(path_, bad);
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "localization.inlier_px");
  }
}

TEST_F(BodyModelFile, SaveIntoAMissingDirectoryThrowsNamingThePath) {
  const std::string path = (dir_ / "no" / "such" / "model.yaml").string();
  try {
    awkwardModel().save(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------------------ learner

namespace {

/// An arm of two rigid parts with different features: A (60 in a 160 x 60 px box around (320, 240)) and
/// B (40 in a 100 x 50 box around (470, 300)); and 5 "one-off" features on A, each seen in one training frame only.
struct SyntheticArm {
  explicit SyntheticArm(cv::RNG& rng)
      : a(randomPart(rng, 60, kCentreA, 80.0, 30.0)),
        b(randomPart(rng, 40, kCentreB, 50.0, 25.0)),
        one_offs(randomPart(rng, 5, kCentreA, 80.0, 30.0)) {}

  static constexpr int kTagB = 100, kTagOneOff = 200;
  const cv::Point2d kCentreA{320.0, 240.0}, kCentreB{470.0, 300.0};
  std::vector<vision::BodyModelEntry> a, b, one_offs;
};

/// A body observation: the whole arm and 50 background features in the frame, and the members of the selected
/// cluster: 60-80 % of part A's features (of_a) or of part B's, plus one-off feature `one_off` (when >= 0, of A).
struct Observation {
  Frame frame;
  std::vector<int> members;    ///< frame indices
  std::vector<int> a_members;  ///< indices into arm.a of the A features among the members
  vision::Similarity2d T_a;    ///< A's part frame (as built) -> this frame
};

vision::Similarity2d randomMotion(cv::RNG& rng, const cv::Point2d& centre) {
  const double theta_deg = rng.uniform(-60.0, 60.0);
  return aboutCentre(centre, theta_deg, cv::Point2d(rng.uniform(-100.0, 100.0), rng.uniform(-100.0, 100.0)));
}

Observation observe(const SyntheticArm& arm, bool of_a, int one_off, cv::RNG& rng, double sigma_px = 0.3,
                    double angle_noise_deg = 3.0) {
  Observation o;
  o.T_a = randomMotion(rng, arm.kCentreA);
  const vision::Similarity2d T_b = randomMotion(rng, arm.kCentreB);
  std::vector<Item> items = partSeenAt(arm.a, o.T_a, rng, sigma_px, angle_noise_deg);
  for (Item it : partSeenAt(arm.b, T_b, rng, sigma_px, angle_noise_deg)) {
    it.tag += SyntheticArm::kTagB;
    items.push_back(it);
  }
  if (one_off >= 0) {
    Item it = partSeenAt({arm.one_offs[static_cast<std::size_t>(one_off)]}, o.T_a, rng, sigma_px, angle_noise_deg)[0];
    it.tag = SyntheticArm::kTagOneOff + one_off;
    items.push_back(it);
  }
  o.frame = shuffled(concat(items, background(rng, 50)), rng);
  const int n = of_a ? 60 : 40;
  const int count = static_cast<int>(std::lround(rng.uniform(0.6, 0.8) * n));
  for (int i : randomSubset(rng, n, count)) {
    o.members.push_back(o.frame.indexOf(of_a ? i : SyntheticArm::kTagB + i));
    if (of_a) o.a_members.push_back(i);
  }
  if (one_off >= 0) o.members.push_back(o.frame.indexOf(SyntheticArm::kTagOneOff + one_off));
  return o;
}

/// 30 observations: frames k % 3 == 2 (10 of them) saw part B, the other 20 part A; the first 5 A frames each also
/// saw one one-off feature.
class BodyModelLearnerArm : public ::testing::Test {
 protected:
  BodyModelLearnerArm() : rng_(90210), arm_(rng_) {
    int a_frames = 0;
    for (int k = 0; k < 30; ++k) {
      const bool of_a = k % 3 != 2;
      observations_.push_back(observe(arm_, of_a, of_a && a_frames < 5 ? a_frames : -1, rng_));
      if (of_a) ++a_frames;
    }
  }

  vision::BodyModel learn(const vision::BodyModelLearnerConfig& config, vision::BodyModelReport* report) const {
    vision::BodyModelLearner learner(config);
    for (const Observation& o : observations_) learner.add(o.frame.set, o.members);
    EXPECT_EQ(learner.frames(), 30u);
    return learner.build(report);
  }

  /// In how many training frames each A feature was a member.
  std::vector<int> seenCounts() const {
    std::vector<int> seen(arm_.a.size(), 0);
    for (const Observation& o : observations_) {
      for (int i : o.a_members) ++seen[static_cast<std::size_t>(i)];
    }
    return seen;
  }

  /// Which of `part` has exactly this descriptor, -1 when none.
  static int whichOf(const std::vector<vision::BodyModelEntry>& part, const Descriptor& d) {
    for (std::size_t i = 0; i < part.size(); ++i) {
      if (part[i].descriptor == d) return static_cast<int>(i);
    }
    return -1;
  }

  cv::RNG rng_;
  SyntheticArm arm_;
  std::vector<Observation> observations_;
};

}  // namespace

TEST_F(BodyModelLearnerArm, LearnsThePartMostObservationsShare) {
  vision::BodyModelReport report;
  const vision::BodyModel model = learn(vision::BodyModelLearnerConfig(), &report);
  EXPECT_EQ(report.frames, 30);
  EXPECT_EQ(report.usable, 30);
  EXPECT_EQ(report.aligned, 20) << "the 20 frames of part A, none of B";
  ASSERT_GE(report.seed, 0);
  ASSERT_LT(report.seed, 30);
  EXPECT_NE(report.seed % 3, 2) << "the seed is a frame of part A";
  EXPECT_EQ(report.entries, 60);
  ASSERT_EQ(model.size(), 60u) << "every A feature (each seen in >= 2 frames), no B feature, no one-off";

  const std::vector<int> seen = seenCounts();
  const vision::Similarity2d T_seed = observations_[static_cast<std::size_t>(report.seed)].T_a;
  std::vector<bool> used(arm_.a.size(), false);
  for (std::size_t k = 0; k < model.size(); ++k) {
    const vision::BodyModelEntry& e = model.entries()[k];
    const int i = whichOf(arm_.a, e.descriptor);
    ASSERT_GE(i, 0) << "entry " << k << " is not one of A's features";
    EXPECT_FALSE(used[static_cast<std::size_t>(i)]) << "A feature " << i << " twice";
    used[static_cast<std::size_t>(i)] = true;
    EXPECT_EQ(e.support, seen[static_cast<std::size_t>(i)]) << "A feature " << i;
    EXPECT_LT(distance(e.position, T_seed.apply(arm_.a[static_cast<std::size_t>(i)].position)), 0.5)
        << "in the seed frame; A feature " << i;
    // The SIFT orientation in the seed frame too, whichever frame the feature was first seen in (+-3 deg noise).
    const double turned = wrap360(arm_.a[static_cast<std::size_t>(i)].angle_deg + T_seed.theta / kDeg);
    EXPECT_LT(std::abs(std::remainder(e.angle_deg - turned, 360.0)), 4.0) << "A feature " << i;
    if (k > 0) {
      EXPECT_LE(e.support, model.entries()[k - 1].support) << "best supported first";
    }
  }

  // typical_inliers: the median (upper, of 20) of the A frames' member counts, each fully explained by the model.
  std::vector<int> counts;
  for (const Observation& o : observations_) {
    if (!o.a_members.empty()) counts.push_back(static_cast<int>(o.a_members.size()));
  }
  ASSERT_EQ(counts.size(), 20u);
  std::sort(counts.begin(), counts.end());
  EXPECT_EQ(model.typicalInliers(), counts[10]);
  EXPECT_EQ(report.typical_inliers, counts[10]);
}

TEST_F(BodyModelLearnerArm, ReferenceIsAFixedMaterialPointOfThePart) {
  vision::BodyModelReport report;
  const vision::BodyModel model = learn(vision::BodyModelLearnerConfig(), &report);
  // Built as the support-weighted centroid: in A's own coordinates, sum(seen_i a_i) / sum(seen_i).
  const std::vector<int> seen = seenCounts();
  cv::Point2d sum(0, 0);
  double weight = 0;
  for (std::size_t i = 0; i < arm_.a.size(); ++i) {
    sum += seen[i] * arm_.a[i].position;
    weight += seen[i];
  }
  const cv::Point2d material = sum / weight;
  EXPECT_LT(distance(model.reference(), observations_[static_cast<std::size_t>(report.seed)].T_a.apply(material)), 0.5);

  cv::RNG rng(77);
  const vision::Similarity2d T1 = aboutCentre(arm_.kCentreA, 25.0, cv::Point2d(-40.0, 35.0));
  const vision::Similarity2d T2 = aboutCentre(arm_.kCentreA, -45.0, cv::Point2d(70.0, -20.0));
  auto testFrame = [&](const vision::Similarity2d& T) {
    std::vector<Item> items = partSeenAt(arm_.a, T, rng, 0.3, 3.0);
    for (Item it : partSeenAt(arm_.b, randomMotion(rng, arm_.kCentreB), rng, 0.3, 3.0)) {
      it.tag += SyntheticArm::kTagB;
      items.push_back(it);
    }
    return shuffled(concat(items, background(rng, 200)), rng);
  };
  const vision::BodyLocalization l1 = model.localize(testFrame(T1).set);
  const vision::BodyLocalization l2 = model.localize(testFrame(T2).set);
  ASSERT_TRUE(l1.found) << l1.reason;
  ASSERT_TRUE(l2.found) << l2.reason;
  EXPECT_EQ(l1.inliers, 60);
  EXPECT_EQ(l2.inliers, 60);
  EXPECT_LT(distance(l2.position, T2.apply(T1.inverse().apply(l1.position))), 0.5);
  EXPECT_LT(distance(l1.position, T1.apply(material)), 0.5);
  EXPECT_LT(distance(l2.position, T2.apply(material)), 0.5);
  EXPECT_DOUBLE_EQ(l1.confidence, 1.0) << "60 inliers >= the typical " << model.typicalInliers();
}

TEST_F(BodyModelLearnerArm, FeaturesSeenInOneFrameOnlyAreDroppedWithMinSupportTwo) {
  vision::BodyModelLearnerConfig config;
  config.min_support = 2;
  const vision::BodyModel strict = learn(config, nullptr);
  for (const vision::BodyModelEntry& e : strict.entries()) {
    EXPECT_EQ(whichOf(arm_.one_offs, e.descriptor), -1) << "a one-off feature in the model";
    EXPECT_EQ(whichOf(arm_.b, e.descriptor), -1) << "a B feature in the model";
    EXPECT_GE(e.support, 2);
  }

  config.min_support = 1;
  const vision::BodyModel lax = learn(config, nullptr);
  EXPECT_EQ(lax.size(), 65u) << "with min_support 1 the 5 one-offs are kept";
  int one_offs = 0;
  for (const vision::BodyModelEntry& e : lax.entries()) {
    if (whichOf(arm_.one_offs, e.descriptor) >= 0) {
      ++one_offs;
      EXPECT_EQ(e.support, 1);
    }
  }
  EXPECT_EQ(one_offs, 5);

  config.max_entries = 10;
  const vision::BodyModel capped = learn(config, nullptr);
  ASSERT_EQ(capped.size(), 10u);
  int least_kept = INT_MAX;
  for (const vision::BodyModelEntry& e : capped.entries()) least_kept = std::min(least_kept, e.support);
  std::vector<int> seen = seenCounts();
  std::sort(seen.rbegin(), seen.rend());
  EXPECT_EQ(least_kept, seen[9]) << "the 10 best supported are kept";
}

TEST_F(BodyModelLearnerArm, TooFewFramesThrowSayingHowMany) {
  vision::BodyModelLearner learner;
  vision::BodyModelReport report;
  // 8 full observations and 4 of only 3 features (fewer than min_alignment_inliers = 6).
  for (std::size_t k = 0; k < 8; ++k) learner.add(observations_[k].frame.set, observations_[k].members);
  const Observation& o = observations_[0];
  for (int k = 0; k < 4; ++k) learner.add(o.frame.set, {o.members[0], o.members[1], o.members[2]});
  try {
    learner.build(&report);
    FAIL() << "no exception";
  } catch (const vision::BodyModelError& e) {
    EXPECT_STREQ(e.what(), "body model: 8 of 12 body observations have 6 or more features, need 10");
  }
  EXPECT_EQ(report.frames, 12);
  EXPECT_EQ(report.usable, 8);

  learner.clear();
  EXPECT_EQ(learner.frames(), 0u);
  EXPECT_THROW(learner.build(), vision::BodyModelError);
}

TEST_F(BodyModelLearnerArm, TooFewFramesOfOnePartThrowSayingHowMany) {
  // 6 frames of A (k = 0, 1, 3, 4, 6, 7) and 6 of B (k = 2, 5, ..., 17): 12 usable, but only 6 show one part.
  vision::BodyModelLearner learner;
  int a = 0, b = 0;
  for (const Observation& o : observations_) {
    const bool of_a = !o.a_members.empty();
    if ((of_a && a < 6) || (!of_a && b < 6)) {
      learner.add(o.frame.set, o.members);
      ++(of_a ? a : b);
    }
  }
  ASSERT_EQ(learner.frames(), 12u);
  vision::BodyModelReport report;
  try {
    learner.build(&report);
    FAIL() << "no exception";
  } catch (const vision::BodyModelError& e) {
    EXPECT_STREQ(e.what(), "body model: only 6 of 12 body observations show one rigid part of the arm, need 10");
  }
  EXPECT_EQ(report.usable, 12);
  EXPECT_EQ(report.aligned, 6);
}

TEST_F(BodyModelLearnerArm, TooFewWellSupportedFeaturesThrow) {
  vision::BodyModelLearnerConfig config;
  config.min_support = 21;  // 20 A frames: no feature can be seen in 21
  try {
    learn(config, nullptr);
    FAIL() << "no exception";
  } catch (const vision::BodyModelError& e) {
    EXPECT_STREQ(e.what(), "body model: only 0 features were seen in 21 or more training frames, need 4");
  }
}

TEST_F(BodyModelLearnerArm, AddRefusesBadMembersAndAddsNothing) {
  vision::BodyModelLearner learner;
  const vision::FeatureSet& set = observations_[0].frame.set;
  learner.add(set, {0, 1, 2});
  ASSERT_EQ(learner.frames(), 1u);
  const int n = static_cast<int>(set.size());
  try {
    learner.add(set, {0, n});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("member index " + std::to_string(n) + " out of range"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(learner.add(set, {-1}), std::invalid_argument);
  vision::FeatureSet malformed = set;
  malformed.descriptors = set.descriptors.rowRange(0, n - 1).clone();
  EXPECT_THROW(learner.add(malformed, {0}), std::invalid_argument);
  EXPECT_EQ(learner.frames(), 1u) << "refused adds add nothing";
  learner.add(set, {});
  EXPECT_EQ(learner.frames(), 2u);
}

TEST(BodyModelLearnerConfig, ValidationNamesTheField) {
  auto field = [](auto edit) {
    vision::BodyModelLearnerConfig c;
    edit(c);
    return vcl_testing::rejectedField(c);
  };
  using C = vision::BodyModelLearnerConfig;
  EXPECT_EQ(field([](C&) {}), "(accepted)");
  EXPECT_EQ(field([](C& c) { c.min_frames = 1; }), "learner.min_frames");
  EXPECT_EQ(field([](C& c) { c.min_frames = 100001; }), "learner.min_frames");
  EXPECT_EQ(field([](C& c) { c.min_frames = 2; }), "(accepted)");
  EXPECT_EQ(field([](C& c) { c.min_alignment_inliers = 1; }), "learner.min_alignment_inliers");
  EXPECT_EQ(field([](C& c) { c.min_alignment_inliers = 1001; }), "learner.min_alignment_inliers");
  EXPECT_EQ(field([](C& c) { c.min_support = 0; }), "learner.min_support");
  EXPECT_EQ(field([](C& c) { c.min_support = 1001; }), "learner.min_support");
  EXPECT_EQ(field([](C& c) { c.min_support = 1; }), "(accepted)");
  EXPECT_EQ(field([](C& c) { c.max_entries = 3; }), "learner.max_entries");
  EXPECT_EQ(field([](C& c) { c.max_entries = 100001; }), "learner.max_entries");
  EXPECT_EQ(field([](C& c) { c.max_entries = 4; }), "(accepted)");
  EXPECT_EQ(field([](C& c) { c.localization.ratio = 2.0; }), "localization.ratio");
  EXPECT_EQ(field([](C& c) { c.localization.min_votes = 0; }), "localization.min_votes");

  C bad;
  bad.min_frames = 0;
  try {
    vision::BodyModelLearner learner(bad);
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "learner.min_frames");
  }
}
