#include "visual_collision_learning/vision/feature_matcher.h"

#include "visual_collision_learning/vision/config_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace vision = visual_collision_learning::vision;

namespace {

/// A descriptor with the given (dimension, value) entries, zero elsewhere.
std::vector<float> descriptor(std::initializer_list<std::pair<int, float>> entries) {
  std::vector<float> d(vision::kDescriptorSize, 0.0f);
  for (const auto& e : entries) d[e.first] = e.second;
  return d;
}

struct Feature {
  float x, y;
  std::vector<float> d;
};

vision::FeatureSet makeSet(const std::vector<Feature>& features) {
  vision::FeatureSet set;
  set.descriptors.create(static_cast<int>(features.size()), vision::kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < features.size(); ++i) {
    vision::Keypoint k;
    k.x = features[i].x;
    k.y = features[i].y;
    k.size = 4.0f;
    set.keypoints.push_back(k);
    std::copy(features[i].d.begin(), features[i].d.end(), set.descriptors.ptr<float>(static_cast<int>(i)));
  }
  return set;
}

vision::MatchParams params(vision::MatchStrategy strategy, double radius) {
  vision::MatchParams p;
  p.strategy = strategy;
  p.search_radius_px = radius;
  return p;
}

/// A random set and its copy moved by up to 5 px, descriptors perturbed slightly, in shuffled order;
/// truth[i] is the after index of before i.
void randomPair(int n, std::uint64_t seed, vision::FeatureSet& before, vision::FeatureSet& after,
                std::vector<int>& truth) {
  cv::RNG rng(seed);
  std::vector<Feature> b(n), a(n);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.uniform(0, i + 1)]);
  truth.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    b[i].x = rng.uniform(0.0f, 640.0f);
    b[i].y = rng.uniform(0.0f, 480.0f);
    b[i].d.resize(vision::kDescriptorSize);
    for (float& v : b[i].d) v = rng.uniform(0.0f, 100.0f);
    Feature moved = b[i];
    moved.x += rng.uniform(-5.0f, 5.0f);
    moved.y += rng.uniform(-5.0f, 5.0f);
    for (float& v : moved.d) v += rng.uniform(-3.0f, 3.0f);
    a[order[i]] = moved;
    truth[i] = order[i];
  }
  before = makeSet(b);
  after = makeSet(a);
}

}  // namespace

TEST(FeatureMatcher, StrategiesParseAndPrint) {
  for (const char* name : {"plain", "ratio", "mutual", "ratio_mutual"}) {
    EXPECT_EQ(vision::toString(vision::parseMatchStrategy(name)), name);
  }
  try {
    vision::parseMatchStrategy("flann");
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "matching.strategy");
    EXPECT_NE(std::string(e.what()).find("flann"), std::string::npos);
  }
}

TEST(FeatureMatcher, DefaultsAreRatioMutualWithinABoundedRadius) {
  const vision::MatchParams p;
  EXPECT_EQ(p.strategy, vision::MatchStrategy::kRatioMutual);
  EXPECT_DOUBLE_EQ(p.ratio, 0.8);
  EXPECT_GT(p.search_radius_px, 0.0);
}

TEST(FeatureMatcher, ParamsOutOfRangeNameTheParameter) {
  const std::vector<std::pair<std::function<void(vision::MatchParams&)>, std::string>> cases{
      {[](vision::MatchParams& p) { p.ratio = 0.0; }, "matching.ratio"},
      {[](vision::MatchParams& p) { p.ratio = 1.01; }, "matching.ratio"},
      {[](vision::MatchParams& p) { p.search_radius_px = std::nan(""); }, "matching.search_radius_px"},
      {[](vision::MatchParams& p) { p.max_displacement_px = INFINITY; }, "matching.max_displacement_px"},
      {[](vision::MatchParams& p) { p.consistency_radius_px = 0.0; }, "matching.consistency_radius_px"},
      {[](vision::MatchParams& p) { p.consistency_min_neighbours = 0; }, "matching.consistency_min_neighbours"},
      {[](vision::MatchParams& p) { p.consistency_tolerance_px = -1.0; }, "matching.consistency_tolerance_px"},
      {[](vision::MatchParams& p) { p.strategy = static_cast<vision::MatchStrategy>(9); }, "matching.strategy"},
  };
  for (const auto& c : cases) {
    vision::MatchParams p;
    c.first(p);
    try {
      vision::FeatureMatcher matcher(p);
      ADD_FAILURE() << "no exception for " << c.second;
    } catch (const vision::ConfigError& e) {
      EXPECT_EQ(e.parameter(), c.second) << e.what();
    }
  }
}

TEST(FeatureMatcher, ThreeFeaturesEveryStrategyFindsTheHandWorkedAnswer) {
  // Before: three one-hot descriptors. After: the same, shuffled to (2, 0, 1), each perturbed by a
  // known amount, moved by (2, 1) px.
  const vision::FeatureSet before =
      makeSet({{10, 10, descriptor({{0, 10}})}, {50, 10, descriptor({{1, 10}})}, {90, 10, descriptor({{2, 10}})}});
  const vision::FeatureSet after = makeSet({{92, 11, descriptor({{2, 10}, {5, 1}})},
                                            {12, 11, descriptor({{0, 10}, {6, 2}})},
                                            {52, 11, descriptor({{1, 10}, {7, 3}})}});
  for (const auto strategy : {vision::MatchStrategy::kPlain, vision::MatchStrategy::kRatio,
                              vision::MatchStrategy::kMutual, vision::MatchStrategy::kRatioMutual}) {
    for (const double radius : {0.0, 20.0}) {
      const vision::MatchResult r = vision::FeatureMatcher(params(strategy, radius)).match(before, after);
      ASSERT_EQ(r.matches.size(), 3u) << vision::toString(strategy) << " r=" << radius;
      EXPECT_EQ(r.matches[0].before, 0);
      EXPECT_EQ(r.matches[0].after, 1);
      EXPECT_FLOAT_EQ(r.matches[0].distance, 2.0f);
      EXPECT_EQ(r.matches[1].after, 2);
      EXPECT_FLOAT_EQ(r.matches[1].distance, 3.0f);
      EXPECT_EQ(r.matches[2].after, 0);
      EXPECT_FLOAT_EQ(r.matches[2].distance, 1.0f);
      EXPECT_TRUE(r.unmatched_before.empty());
      EXPECT_TRUE(r.unmatched_after.empty());
    }
  }
}

TEST(FeatureMatcher, AmbiguousCaseRatioRejectsWhatPlainGetsWrong) {
  // The true partner (after 0, 2 px away) is at descriptor distance 3; a distractor across the frame
  // (after 1) is at distance 2.8. Plain whole-frame matching takes the distractor; the ratio test sees
  // 2.8 / 3 = 0.93 > 0.8 and rejects; a bounded search never sees the distractor.
  const vision::FeatureSet before = makeSet({{100, 100, descriptor({{0, 10}})}});
  const vision::FeatureSet after =
      makeSet({{102, 100, descriptor({{0, 10}, {1, 3}})}, {500, 400, descriptor({{0, 10}, {2, 2.8f}})}});

  const vision::MatchResult plain =
      vision::FeatureMatcher(params(vision::MatchStrategy::kPlain, 0)).match(before, after);
  ASSERT_EQ(plain.matches.size(), 1u);
  EXPECT_EQ(plain.matches[0].after, 1) << "the paper's matcher picks the distractor";
  EXPECT_FLOAT_EQ(plain.matches[0].distance, 2.8f);
  EXPECT_EQ(plain.unmatched_after, std::vector<int>{0});

  const vision::MatchResult ratio =
      vision::FeatureMatcher(params(vision::MatchStrategy::kRatio, 0)).match(before, after);
  EXPECT_TRUE(ratio.matches.empty());
  EXPECT_EQ(ratio.unmatched_before, std::vector<int>{0});
  EXPECT_EQ(ratio.unmatched_after, (std::vector<int>{0, 1}));

  vision::MatchParams lenient = params(vision::MatchStrategy::kRatio, 0);
  lenient.ratio = 0.95;
  EXPECT_EQ(vision::FeatureMatcher(lenient).match(before, after).matches.size(), 1u) << "0.93 < 0.95 passes";

  const vision::MatchResult bounded =
      vision::FeatureMatcher(params(vision::MatchStrategy::kPlain, 20)).match(before, after);
  ASSERT_EQ(bounded.matches.size(), 1u);
  EXPECT_EQ(bounded.matches[0].after, 0);
  EXPECT_FLOAT_EQ(bounded.matches[0].distance, 3.0f);
}

TEST(FeatureMatcher, RatioPassesASingleCandidate) {
  const vision::FeatureSet before = makeSet({{100, 100, descriptor({{0, 10}})}});
  const vision::FeatureSet after =
      makeSet({{102, 100, descriptor({{0, 10}, {1, 3}})}, {500, 400, descriptor({{0, 10}, {2, 2.8f}})}});
  const vision::MatchResult r = vision::FeatureMatcher(params(vision::MatchStrategy::kRatio, 20)).match(before, after);
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].after, 0);
}

TEST(FeatureMatcher, MutualKeepsOnlyTheAfterFeaturesNearestBefore) {
  // Before 0 and 1 both have after 0 as nearest (distances 0.5 and sqrt(1.25)); after 0's nearest is
  // before 0, so mutual drops before 1. After 1 is far from both.
  const vision::FeatureSet before = makeSet({{10, 10, descriptor({{0, 10}})}, {14, 10, descriptor({{0, 10}, {3, 1}})}});
  const vision::FeatureSet after =
      makeSet({{11, 10, descriptor({{0, 10}, {5, 0.5f}})}, {13, 10, descriptor({{7, 10}})}});
  const vision::MatchResult plain =
      vision::FeatureMatcher(params(vision::MatchStrategy::kPlain, 0)).match(before, after);
  ASSERT_EQ(plain.matches.size(), 2u);
  EXPECT_EQ(plain.matches[0].after, 0);
  EXPECT_EQ(plain.matches[1].after, 0);
  EXPECT_FLOAT_EQ(plain.matches[1].distance, std::sqrt(1.25f));
  EXPECT_EQ(plain.unmatched_after, std::vector<int>{1});

  const vision::MatchResult mutual =
      vision::FeatureMatcher(params(vision::MatchStrategy::kMutual, 0)).match(before, after);
  ASSERT_EQ(mutual.matches.size(), 1u);
  EXPECT_EQ(mutual.matches[0].before, 0);
  EXPECT_EQ(mutual.matches[0].after, 0);
  EXPECT_FLOAT_EQ(mutual.matches[0].distance, 0.5f);
  EXPECT_EQ(mutual.unmatched_before, std::vector<int>{1});
  EXPECT_EQ(mutual.unmatched_after, std::vector<int>{1});
}

TEST(FeatureMatcher, BoundedSearchIgnoresCandidatesBeyondTheRadius) {
  // The identical descriptor is 30 px away; within 20 px there is only a worse one.
  const vision::FeatureSet before = makeSet({{100, 100, descriptor({{0, 10}})}});
  const vision::FeatureSet after =
      makeSet({{130, 100, descriptor({{0, 10}})}, {110, 100, descriptor({{0, 10}, {1, 4}})}});
  const vision::FeatureMatcher within20(params(vision::MatchStrategy::kPlain, 20));
  const vision::FeatureMatcher within30(params(vision::MatchStrategy::kPlain, 30));
  EXPECT_EQ(within20.match(before, after).matches.at(0).after, 1);
  EXPECT_EQ(within30.match(before, after).matches.at(0).after, 0) << "the radius is inclusive";
  const vision::FeatureMatcher within5(params(vision::MatchStrategy::kPlain, 5));
  EXPECT_TRUE(within5.match(before, after).matches.empty());
}

TEST(FeatureMatcher, BoundedSearchEqualsBruteForceWhenTheRadiusCoversTheFrame) {
  vision::FeatureSet before, after;
  std::vector<int> truth;
  randomPair(600, 42, before, after, truth);
  for (const auto strategy : {vision::MatchStrategy::kPlain, vision::MatchStrategy::kRatioMutual}) {
    const vision::MatchResult brute = vision::FeatureMatcher(params(strategy, 0)).match(before, after);
    const vision::MatchResult grid = vision::FeatureMatcher(params(strategy, 2000)).match(before, after);
    ASSERT_EQ(brute.matches.size(), grid.matches.size());
    for (std::size_t k = 0; k < brute.matches.size(); ++k) {
      EXPECT_EQ(brute.matches[k].before, grid.matches[k].before);
      EXPECT_EQ(brute.matches[k].after, grid.matches[k].after);
      EXPECT_EQ(brute.matches[k].distance, grid.matches[k].distance);
    }
  }
}

TEST(FeatureMatcher, RandomPairIsMatchedCorrectlyWithinTheMotionBound) {
  vision::FeatureSet before, after;
  std::vector<int> truth;
  randomPair(2000, 7, before, after, truth);
  const vision::MatchResult r = vision::FeatureMatcher(vision::MatchParams()).match(before, after);
  EXPECT_EQ(r.matches.size(), 2000u);
  for (const vision::Match& m : r.matches) EXPECT_EQ(m.after, truth[m.before]);
  // Radius 8 px covers the largest motion (5 * sqrt(2) = 7.07 px).
  const vision::MatchResult tight =
      vision::FeatureMatcher(params(vision::MatchStrategy::kRatioMutual, 8)).match(before, after);
  EXPECT_EQ(tight.matches.size(), 2000u);
}

TEST(FeatureMatcher, MaxDisplacementDropsLongMatches) {
  const vision::FeatureSet before = makeSet({{100, 100, descriptor({{0, 10}})}, {300, 100, descriptor({{1, 10}})}});
  const vision::FeatureSet after = makeSet({{130, 100, descriptor({{0, 10}})}, {305, 100, descriptor({{1, 10}})}});
  vision::MatchParams p = params(vision::MatchStrategy::kRatioMutual, 0);
  p.max_displacement_px = 20.0;
  const vision::MatchResult r = vision::FeatureMatcher(p).match(before, after);
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].before, 1);
  EXPECT_EQ(r.unmatched_before, std::vector<int>{0});
  EXPECT_EQ(r.unmatched_after, std::vector<int>{0});
}

TEST(FeatureMatcher, ConsistencyCheckDropsAMatchAgainstItsNeighbours) {
  // Nine features on a 3x3 grid (10 px apart) move by (+5, 0); the centre one (index 4) is matched
  // to a feature that moved (-5, 0). Its neighbours' median is (+5, 0): 10 px off, dropped.
  std::vector<Feature> b, a;
  for (int k = 0; k < 9; ++k) {
    const float x = 100.0f + 10.0f * (k % 3), y = 100.0f + 10.0f * (k / 3);
    b.push_back({x, y, descriptor({{k, 10}})});
    a.push_back({x + (k == 4 ? -5.0f : 5.0f), y, descriptor({{k, 10}})});
  }
  const vision::FeatureSet before = makeSet(b), after = makeSet(a);
  vision::MatchParams p = params(vision::MatchStrategy::kRatioMutual, 0);
  EXPECT_EQ(vision::FeatureMatcher(p).match(before, after).matches.size(), 9u);
  p.consistency_check = true;
  p.consistency_radius_px = 15.0;
  p.consistency_min_neighbours = 3;
  p.consistency_tolerance_px = 3.0;
  const vision::MatchResult r = vision::FeatureMatcher(p).match(before, after);
  EXPECT_EQ(r.matches.size(), 8u);
  EXPECT_EQ(r.unmatched_before, std::vector<int>{4});
  EXPECT_EQ(r.unmatched_after, std::vector<int>{4});
}

TEST(FeatureMatcher, EmptySetsLeaveEverythingUnmatched) {
  const vision::FeatureSet empty;
  const vision::FeatureSet one = makeSet({{1, 1, descriptor({{0, 1}})}});
  const vision::FeatureMatcher matcher;
  const vision::MatchResult a = matcher.match(empty, one);
  EXPECT_TRUE(a.matches.empty());
  EXPECT_EQ(a.unmatched_after, std::vector<int>{0});
  const vision::MatchResult b = matcher.match(one, empty);
  EXPECT_EQ(b.unmatched_before, std::vector<int>{0});
  EXPECT_TRUE(matcher.match(empty, empty).matches.empty());
}

TEST(FeatureMatcher, MalformedSetsThrowSayingWhichFrame) {
  vision::FeatureSet bad = makeSet({{1, 1, descriptor({{0, 1}})}});
  bad.descriptors = cv::Mat::zeros(1, 64, CV_32F);
  const vision::FeatureSet good = makeSet({{1, 1, descriptor({{0, 1}})}});
  const vision::FeatureMatcher matcher;
  try {
    matcher.match(good, bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("after frame"), std::string::npos) << e.what();
  }
  EXPECT_THROW(matcher.match(bad, good), std::invalid_argument);
}

TEST(FeatureMatcher, GuidedPassRecoversAKeypointWhoseDescriptorChangedWhereItsNeighboursWent) {
  // Four keypoints move by (+5, 0) with unchanged descriptors; the fifth moves alike but its descriptor
  // changed so much that a distractor at the same distance makes the ratio test refuse it.
  std::vector<Feature> b, a;
  for (int k = 0; k < 4; ++k) {
    b.push_back({100.0f + 10 * k, 100.0f, descriptor({{k, 100.0f}})});
    a.push_back({105.0f + 10 * k, 100.0f, descriptor({{k, 100.0f}})});
  }
  b.push_back({115.0f, 110.0f, descriptor({{10, 100.0f}})});
  a.push_back({120.0f, 110.0f, descriptor({{10, 60.0f}, {11, 50.0f}})});  // the true one, changed: 64.0 away
  a.push_back({112.0f, 118.0f, descriptor({{10, 60.0f}, {12, 50.0f}})});  // a distractor just as far away
  vision::MatchParams p = params(vision::MatchStrategy::kRatioMutual, 30.0);
  const vision::MatchResult plain_pass = vision::FeatureMatcher(p).match(makeSet(b), makeSet(a));
  ASSERT_EQ(plain_pass.matches.size(), 4u);  // ratio 1.0 refuses the fifth
  p.guided = true;
  p.guided_radius_px = 2.0;
  p.guided_max_distance = 100.0;
  const vision::MatchResult guided = vision::FeatureMatcher(p).match(makeSet(b), makeSet(a));
  ASSERT_EQ(guided.matches.size(), 5u);
  EXPECT_EQ(guided.matches[4].before, 4);
  EXPECT_EQ(guided.matches[4].after, 4);  // predicted (120, 110): the distractor lies 8.5 px away
  EXPECT_NEAR(guided.matches[4].distance, std::sqrt(40.0f * 40.0f + 50.0f * 50.0f), 1e-3);
  EXPECT_EQ(guided.unmatched_after, std::vector<int>{5});
  // Too far in descriptor space: not taken, however good the position.
  p.guided_max_distance = 50.0;
  EXPECT_EQ(vision::FeatureMatcher(p).match(makeSet(b), makeSet(a)).matches.size(), 4u);
}

TEST(FeatureMatcher, GuidedPassNeedsEnoughMatchedNeighbours) {
  std::vector<Feature> b{{100.0f, 100.0f, descriptor({{0, 100.0f}})}, {110.0f, 100.0f, descriptor({{10, 100.0f}})}};
  std::vector<Feature> a{{105.0f, 100.0f, descriptor({{0, 100.0f}})},
                         {115.0f, 100.0f, descriptor({{10, 60.0f}, {11, 50.0f}})},
                         {108.0f, 104.0f, descriptor({{10, 60.0f}, {12, 50.0f}})}};
  vision::MatchParams p = params(vision::MatchStrategy::kRatioMutual, 30.0);
  p.guided = true;
  p.guided_max_distance = 100.0;
  p.guided_min_neighbours = 2;  // only one matched neighbour: no prediction, no guided match
  EXPECT_EQ(vision::FeatureMatcher(p).match(makeSet(b), makeSet(a)).matches.size(), 1u);
  p.guided_min_neighbours = 1;
  EXPECT_EQ(vision::FeatureMatcher(p).match(makeSet(b), makeSet(a)).matches.size(), 2u);
}

TEST(FeatureMatcher, GuidedParamsOutOfRangeNameTheParameter) {
  vision::MatchParams p;
  p.guided_radius_px = 0.0;
  try {
    p.validate();
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "matching.guided_radius_px");
  }
}
