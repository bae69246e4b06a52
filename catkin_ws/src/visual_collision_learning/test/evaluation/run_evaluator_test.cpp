#include "visual_collision_learning/evaluation/run_evaluator.h"

#include "grid_fixture.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vcl = visual_collision_learning;
namespace ev = vcl::evaluation;

namespace {

/// A camera at the world origin looking along +z (optical = world), f = 100 px, c = (50, 40), 100 x 80 px.
ev::EvaluationConfig config() {
  ev::EvaluationConfig c;
  c.learner_body = "cluster";
  c.camera.fx = c.camera.fy = 100;
  c.camera.cx = 50;
  c.camera.cy = 40;
  c.camera.width = 100;
  c.camera.height = 80;
  c.primary_matcher = "ratio";
  return c;
}

/// 100 x 80 labels with a link-2 bar over columns 40..59 and rows 30..39.
ev::SharedImage barLabels() {
  cv::Mat labels(80, 100, CV_8UC1, cv::Scalar(0));
  labels(cv::Rect(40, 30, 20, 10)).setTo(2);
  return {labels, nullptr};
}

ev::SharedImage depth(float z) { return {cv::Mat(80, 100, CV_32FC1, cv::Scalar(z)), nullptr}; }

/// Link 2 from world (0, y, 2) along +x, 0.2 m long (a hand for x in [0.1, 0.2], pixels u in [55, 60)).
ev::FrameTruth truth(std::uint32_t id, double y) {
  ev::FrameTruth t;
  t.id = id;
  t.link2.translation() = Eigen::Vector3d(0.0, y, 2.0);
  t.tool.translation() = Eigen::Vector3d(0.2, y, 2.0);
  return t;
}

ev::BodyInput body(std::int64_t stamp, std::uint32_t id, const std::string& matcher, double u, double v) {
  ev::BodyInput b;
  b.stamp_ns = stamp;
  b.id = id;
  b.matcher = matcher;
  b.found = true;
  b.position_px = Eigen::Vector2d(u, v);
  b.displacement_px = Eigen::Vector2d(0.0, 10.0);
  return b;
}

}  // namespace

TEST(RunEvaluator, ABodyWaitsForItsLabelsAndEveryMatcherIsJudged) {
  std::vector<std::string> verdicts;
  ev::RunEvaluator evaluator(config(), [&](const ev::BodyInput& b, const ev::BodyVerdict& v) {
    verdicts.push_back(b.matcher + (v.on_link ? " on" : v.near_link ? " near" : " off"));
  });
  evaluator.addBody(body(100, 1, "ratio", 45, 35));  // before its frame
  evaluator.addBody(body(100, 1, "plain", 30, 35));  // 10 px left of the bar
  EXPECT_TRUE(verdicts.empty());
  evaluator.addLabels(100, barLabels());
  EXPECT_EQ(verdicts, (std::vector<std::string>{"ratio on", "plain near"}));
  evaluator.addBody(body(100, 1, "mutual", 5, 75));  // after: judged at once
  EXPECT_EQ(verdicts.back(), "mutual off");
  evaluator.metrics().addProbe(ev::kBodyAcquisitionPhase, 1);
  EXPECT_EQ(evaluator.metrics().bodies().tally("ratio").on, 1);
  EXPECT_EQ(evaluator.metrics().bodies().tally("plain").near, 1);
  EXPECT_EQ(evaluator.unjudged(), 0u);
}

TEST(RunEvaluator, MatchesAreJudgedOnceBothFramesAreComplete) {
  ev::RunEvaluator evaluator(config());
  ev::MatchesInput m;
  m.stamp_ns = 200;
  m.before_stamp_ns = 100;
  m.id = 7;
  m.matcher = "ratio";
  m.pairs = {{0, 0}, {1, 1}, {3, 2}};  // 0 right, 1 wrong, 2 unmatched; 3 is proximal, 4 background
  evaluator.addMatches(m);  // first, then the frames in any order
  evaluator.addKeypoints(200, {{56, 36}, {30, 30}, {58, 38}});
  evaluator.addTruth(200, truth(7, -0.08));  // link 2 moved 0.02 m along +y: +1 px in v
  evaluator.addLabels(100, barLabels());
  evaluator.addTruth(100, truth(6, -0.1));
  evaluator.addKeypoints(100, {{56, 35}, {57, 36}, {58, 37}, {45, 35}, {10, 10}});
  evaluator.metrics().addProbe(ev::kBodyAcquisitionPhase, 7);
  EXPECT_EQ(evaluator.metrics().matches().tally("ratio").pairs, 0);  // the before frame has no depth yet
  evaluator.addDepth(100, depth(2.0f));
  const ev::MatchTally t = evaluator.metrics().matches().tally("ratio");
  EXPECT_EQ(t.pairs, 1);
  EXPECT_EQ(t.counts.features, 3);
  EXPECT_EQ(t.counts.success, 1);
  EXPECT_EQ(t.counts.wrong, 1);
  EXPECT_EQ(t.counts.no_match, 1);
  // The same pair at 1, 2 and 3 px (the default match_tolerances_px): point 1's true position (57, 37) is 1.4 px
  // from the after keypoint (56, 36), re-detected at 2 and 3 px only.
  ASSERT_EQ(t.at.size(), 3u);
  EXPECT_EQ(t.at[0].success, 1);
  EXPECT_EQ(t.at[0].wrong, 1);
  EXPECT_EQ(t.at[0].no_match, 1);
  EXPECT_EQ(t.at[0].repeatable, 2);
  EXPECT_EQ(t.at[1].repeatable, 3);
  EXPECT_EQ(t.at[2].repeatable, 3);
}

TEST(RunEvaluator, ThePrimaryBodyJoinsItsStepForTheJacobianBlock) {
  ev::RunEvaluator evaluator(config());
  Eigen::Matrix2d J;
  J << 0, 0, 0, 50;
  // Held out: the step first, the body later; J dq = (0, 5) against the body's (0, 10): 0.5, 5 px.
  evaluator.addStep({3, Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0.6)});
  evaluator.addBody(body(300, 3, "plain", 45, 35));  // not the primary matcher: no observation
  evaluator.addBody(body(300, 3, "ratio", 45, 35));
  evaluator.metrics().addProbe(ev::kJacobianLearningPhase, 1);
  evaluator.metrics().addProbe(ev::kJacobianPredictionPhase, 3);
  const auto grid = ev::test::uniformGrid(J);
  const std::string dump = evaluator.metrics().toJson(&grid, 1.0).dump();
  EXPECT_NE(dump.find("\"held_out\": {\n      \"planned\": 1,\n      \"used\": 1,\n      \"median_rel_error\": 0.5,"),
            std::string::npos)
      << dump;
}

TEST(RunEvaluator, TheTrackedBodyJoinsItsStepWhenTheLearnersFollowIt) {
  ev::EvaluationConfig c = config();
  c.learner_body = "tracked";
  ev::RunEvaluator evaluator(c);
  Eigen::Matrix2d J;
  J << 0, 0, 0, 50;
  evaluator.addStep({3, Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0.6)});
  evaluator.addBody(body(300, 3, "ratio", 45, 35));  // the cluster: judged, but not the Jacobian's observation
  ev::BodyInput tracked = body(300, 3, "tracked", 45, 35);
  tracked.displacement_px = Eigen::Vector2d(0.0, 6.0);  // J dq = (0, 5) against (0, 6): 1/6
  evaluator.addTrackedBody(tracked);
  evaluator.metrics().addProbe(ev::kJacobianLearningPhase, 1);
  evaluator.metrics().addProbe(ev::kJacobianPredictionPhase, 3);
  const auto grid = ev::test::uniformGrid(J);
  const std::string dump = evaluator.metrics().toJson(&grid, 1.0).dump();
  EXPECT_NE(dump.find("\"held_out\": {\n      \"planned\": 1,\n      \"used\": 1,\n      \"median_rel_error\": 0.166667,"),
            std::string::npos)
      << dump;
  c.learner_body = "both";
  try {
    ev::RunEvaluator bad(c);
    FAIL() << "no exception";
  } catch (const vcl::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "body_source");
  }
}

TEST(RunEvaluator, AnObservationOlderThanTheWindowIsCountedUnjudged) {
  ev::RunEvaluator evaluator(config());
  for (std::int64_t stamp = 1000; stamp < 1000 + static_cast<std::int64_t>(ev::RunEvaluator::kFrameCapacity); ++stamp) {
    evaluator.addLabels(stamp, barLabels());
  }
  evaluator.addBody(body(999, 1, "plain", 45, 35));  // its frame is older than all 32 held
  EXPECT_EQ(evaluator.unjudged(), 1u);
  // The primary matcher's body is judged twice, its verdict and its material point (body_cluster): both lost.
  evaluator.addBody(body(998, 2, "ratio", 45, 35));
  EXPECT_EQ(evaluator.unjudged(), 3u);
}

TEST(RunEvaluator, TrackedAndClusterBodiesFindTheMaterialPointUnderThem) {
  ev::RunEvaluator evaluator(config());
  // Link 1 over columns 10..29, link 2 over 40..59, rows 30..39; depth 2 m. The frame's left camera sits 1 m
  // below the configured one (which is at the origin): a pixel (u, v) sees world ((u - 50) / 50, (v - 40) / 50, 1)
  // — with the configured pose instead, z would be 2 and every point 1 m off its link.
  cv::Mat labels(80, 100, CV_8UC1, cv::Scalar(0));
  labels(cv::Rect(10, 30, 20, 10)).setTo(1);
  labels(cv::Rect(40, 30, 20, 10)).setTo(2);
  ev::FrameTruth t;
  t.link1.translation() = Eigen::Vector3d(-0.8, -0.1, 1.0);
  t.link2.translation() = Eigen::Vector3d(-0.2, -0.1, 1.0);
  t.left_camera.translation() = Eigen::Vector3d(0.0, 0.0, -1.0);
  for (std::int64_t stamp : {100, 200}) {
    evaluator.addLabels(stamp, {labels, nullptr});
    evaluator.addTruth(stamp, t);
  }
  evaluator.addDepth(100, depth(2.0f));
  // On link 2 around (45, 35), world (-0.1, -0.1, 1), link 2's (0.1, 0, 0): 20 mm away along x or y each.
  evaluator.addTrackedBody(body(100, 1, "tracker", 44, 35));
  evaluator.addTrackedBody(body(100, 2, "tracker", 46, 35));
  evaluator.addTrackedBody(body(100, 3, "tracker", 45, 34));
  evaluator.addTrackedBody(body(200, 4, "tracker", 45, 36));  // before its frame's depth: waits for it
  evaluator.addTrackedBody(body(100, 5, "tracker", 70, 60));  // off the arm
  evaluator.addTrackedBody(body(100, 6, "tracker", 20, 35));  // on link 1
  ev::BodyInput lost = body(100, 7, "tracker", 45, 35);
  lost.found = false;
  evaluator.addTrackedBody(lost);
  EXPECT_EQ(evaluator.metrics().tracking().summary().modal_link_rate, 3.0 / 6.0);  // one still waiting
  evaluator.addDepth(200, depth(2.0f));

  const ev::BodyTrackingSummary s = evaluator.metrics().tracking().summary();
  EXPECT_EQ(s.observations, 7);
  EXPECT_EQ(s.found, 6);
  EXPECT_EQ(s.modal_link, 2);
  EXPECT_DOUBLE_EQ(s.modal_link_rate, 4.0 / 6.0);
  EXPECT_NEAR(s.spread_mm, 20.0, 1e-9);
  EXPECT_NEAR((s.mean_point_in_link_m - Eigen::Vector3d(0.1, 0.0, 0.0)).norm(), 0.0, 1e-12);

  // The cluster: the primary matcher's bodies only.
  evaluator.addBody(body(100, 8, "ratio", 45, 35));
  evaluator.addBody(body(100, 8, "plain", 20, 35));
  const ev::BodyTrackingSummary c = evaluator.metrics().cluster().summary();
  EXPECT_EQ(c.observations, 1);
  EXPECT_EQ(c.modal_link, 2);
  EXPECT_EQ(c.spread_mm, 0.0);
  EXPECT_NEAR((c.mean_point_in_link_m - Eigen::Vector3d(0.1, 0.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(evaluator.unjudged(), 0u);
}

TEST(RunEvaluator, ThePrimaryBodyNamesThePrimaryMatcherAndIsTimed) {
  ev::EvaluationConfig c = config();
  c.primary_matcher.clear();
  ev::RunEvaluator evaluator(c);
  ev::BodyInput b = body(100, 1, "ratio_mutual", 45, 35);
  b.processing_ms = 12.5;
  evaluator.addPrimaryBody(b);
  evaluator.addPrimaryBody(body(200, 2, "plain", 45, 35));  // the first names it
  EXPECT_EQ(evaluator.metrics().primaryMatcher(), "ratio_mutual");
  EXPECT_EQ(evaluator.metrics().cluster().summary().observations, 1);
  EXPECT_NE(evaluator.metrics().toJson(nullptr, 1.0).dump().find("\"body_detection_ms\": 12.5,"), std::string::npos);
}
