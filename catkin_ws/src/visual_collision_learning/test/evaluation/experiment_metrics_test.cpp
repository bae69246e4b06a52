#include "visual_collision_learning/evaluation/experiment_metrics.h"

#include "grid_fixture.h"

#include <gtest/gtest.h>

#include <vector>

namespace vcl = visual_collision_learning;
namespace ev = vcl::evaluation;

namespace {

ev::EvaluationConfig config() {
  ev::EvaluationConfig c;
  const vcl::sim::SceneConfig scene;
  c.arm = scene.arm;
  c.camera = vcl::sim::makeStereoRig(scene.camera).left;
  return c;
}

ev::BodyVerdict found(bool on) {
  ev::BodyVerdict v;
  v.found = true;
  v.near_link = true;
  v.on_link = on;
  return v;
}

}  // namespace

TEST(ExperimentMetrics, RefusesThresholdsOutOfRangeNamingThem) {
  ev::EvaluationConfig c = config();
  c.near_link_px = 0;
  try {
    ev::ExperimentMetrics m(c);
    FAIL() << "near_link_px = 0 accepted";
  } catch (const vcl::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "near_link_px");
  }
  c = config();
  c.match_tolerance_px = 50;
  try {
    ev::ExperimentMetrics m(c);
    FAIL() << "match_tolerance_px = 50 accepted";
  } catch (const vcl::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "match_tolerance_px");
  }
  c = config();
  c.match_tolerances_px = {1.0, 50.0};
  try {
    ev::ExperimentMetrics m(c);
    FAIL() << "match_tolerances_px[1] = 50 accepted";
  } catch (const vcl::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "match_tolerances_px[1]");
    EXPECT_STREQ(e.what(), "match_tolerances_px[1]: must be in (0, 50) px, got 50");
  }
  c.match_tolerances_px = {0.0};
  EXPECT_THROW(ev::ExperimentMetrics{c}, vcl::ConfigError);
  c.match_tolerances_px = {2.0, 1.0, 2.0};
  try {
    ev::ExperimentMetrics m(c);
    FAIL() << "a tolerance twice accepted";
  } catch (const vcl::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "match_tolerances_px[2]");
  }
  c.match_tolerances_px = {};  // no at_px: allowed
  EXPECT_NO_THROW(ev::ExperimentMetrics{c});
  c = config();
  c.camera_noise_stddev = -1;
  try {
    ev::ExperimentMetrics m(c);
    FAIL() << "a negative noise accepted";
  } catch (const vcl::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "scene.simulation.pixel_noise_stddev");
  }
}

TEST(ExperimentMetrics, TheToleranceIsTheEvaluatorsOwnAndTheNoiseTheScenes) {
  // Nothing of a matcher's configuration reaches the evaluation's: its defaults are its own.
  const ev::EvaluationConfig defaults;
  EXPECT_EQ(defaults.match_tolerance_px, 3.0);
  EXPECT_EQ(defaults.match_tolerances_px, (std::vector<double>{1.0, 2.0, 3.0}));
  vcl::sim::SceneConfig scene;
  scene.pixel_noise_stddev = 4.5;
  scene.arm.link_length = {{0.4, 0.3}};
  ev::EvaluationConfig c;
  c.setScene(scene);
  EXPECT_EQ(c.camera_noise_stddev, 4.5);
  EXPECT_EQ(c.arm.link_length[0], 0.4);
  EXPECT_EQ(c.camera.fx, 600.0);
  const std::string dump = ev::ExperimentMetrics(c).toJson(nullptr, 0.0).dump();
  EXPECT_NE(dump.find("\"camera_noise_stddev\": 4.5,\n"), std::string::npos) << dump;
  // The arm block is the scene's arm, not the default one: what make_report.py draws the links with.
  EXPECT_NE(dump.find("\"arm\": {\n    \"link_length_m\": [0.4, 0.3],\n    \"link_width_m\": [0.06, 0.05]\n  },\n"),
            std::string::npos)
      << dump;
}

TEST(ExperimentMetrics, BodyTrackingAndClusterBlocksAndTheTrackedPointOfTheJacobian) {
  ev::ExperimentMetrics m(config());
  m.addProbe("jacobian_learning", 1);
  m.cluster().addObservation(false);
  std::string dump = m.toJson(nullptr, 1.0).dump();
  EXPECT_EQ(dump.find("\"body_tracking\""), std::string::npos) << dump;
  EXPECT_NE(dump.find("\"body_cluster\": {\n    \"observations\": 1,\n    \"found\": 0,\n"), std::string::npos) << dump;
  const auto grid = ev::test::twoByTwoGrid();
  EXPECT_EQ(m.toJson(&grid, 1.0).dump().find("tracked_point"), std::string::npos);  // no tracked observations
  m.tracking().addObservation(true);
  EXPECT_EQ(m.toJson(&grid, 1.0).dump().find("tracked_point"), std::string::npos);  // none on the arm
  m.tracking().addPoint({2, Eigen::Vector3d(0.2, 0, 0.015)});
  dump = m.toJson(&grid, 1.0).dump();
  EXPECT_NE(dump.find("\"body_tracking\": {\n    \"observations\": 1,\n    \"found\": 1,\n    \"modal_link\": 2,\n"),
            std::string::npos)
      << dump;
  // Every cell invalid: a tracked_point with nothing to measure.
  EXPECT_NE(dump.find("\"tracked_point\": {\n      \"median_rel_error\": null,"), std::string::npos) << dump;
  EXPECT_LT(dump.find("\"body_cluster\""), dump.find("\"jacobian\""));
}

TEST(ExperimentMetrics, RoutesProbesByPhaseAndWritesOnlyTheBlocksItHas) {
  ev::ExperimentMetrics m(config());
  m.notePrimaryMatcher("ratio");
  m.notePrimaryMatcher("plain");  // the first one names it
  EXPECT_EQ(m.primaryMatcher(), "ratio");
  m.run().update(7, "jacobian_learning", {"body_acquisition", "jacobian_learning"});
  m.bodies().addVerdict("ratio", 1, found(true));
  m.bodies().addVerdict("ratio", 2, found(false));
  m.addProbe("body_acquisition", 1);
  m.addProbe("body_acquisition", 2);
  m.addProbe("warm_up", 3);  // not a scored phase
  EXPECT_EQ(m.bodies().probes(), 2);
  EXPECT_EQ(m.bodyAcquisitionProgress(), "body found 100.0%, around link 100.0%, on link 50.0%; hand matches right nan%");

  const std::string dump = m.toJson(nullptr, 1.0).dump();
  EXPECT_EQ(dump.find("{\n  \"seed\": 7,\n  \"aborted\": false,\n  \"phases\": [\"body_acquisition\", \"jacobian_learning\"],\n"
                      "  \"camera_noise_stddev\": 0,\n"
                      "  \"arm\": {\n    \"link_length_m\": [0.3, 0.25],\n    \"link_width_m\": [0.06, 0.05]\n  },\n"
                      "  \"body_extraction\": {\n    \"poses\": 2,\n"),
            0u)
      << dump;
  EXPECT_EQ(dump.find("\"sift_matching\""), std::string::npos);  // no match counts
  EXPECT_EQ(dump.find("\"jacobian\""), std::string::npos);       // no grid, no learning probes
  EXPECT_EQ(dump.find("\"body_tracking\""), std::string::npos);  // no tracked observations
  EXPECT_EQ(dump.find("\"body_cluster\""), std::string::npos);
  EXPECT_EQ(dump.find("\"reaching\""), std::string::npos);  // no reach goals
  EXPECT_EQ(dump.find("\"avoidance\""), std::string::npos);
  EXPECT_NE(dump.find("\"timing\": {"), std::string::npos);

  m.addProbe("jacobian_learning", 10);
  EXPECT_EQ(m.toJson(nullptr, 1.0).dump().find("\"jacobian\""), std::string::npos);  // still no grid
  const auto grid = ev::test::twoByTwoGrid();
  EXPECT_NE(m.toJson(&grid, 1.0).dump().find("\"jacobian\": {\n    \"cells\": 4,"), std::string::npos);
}

TEST(ExperimentMetrics, WritesAReachBlockForEachPhaseThatHadGoals) {
  ev::ExperimentMetrics m(config());
  ev::ReachGoalInput g;
  g.phase = "my_goals";  // a user's own: not scored
  m.reach().addGoal(g);
  EXPECT_EQ(m.toJson(nullptr, 1.0).dump().find("\"reaching\""), std::string::npos);
  g.phase = "reaching";
  g.success = true;
  m.reach().addGoal(g);
  const std::string dump = m.toJson(nullptr, 1.0).dump();
  EXPECT_NE(dump.find("\"reaching\": {\n    \"trials\": 0,\n"), std::string::npos) << dump;
  EXPECT_EQ(dump.find("\"avoidance\""), std::string::npos);
  EXPECT_LT(dump.find("\"reaching\""), dump.find("\"timing\""));
  EXPECT_TRUE(m.reach().hasGoals("reaching"));
}
