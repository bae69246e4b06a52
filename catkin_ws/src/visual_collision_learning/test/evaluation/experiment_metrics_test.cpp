#include "visual_collision_learning/evaluation/experiment_metrics.h"

#include "grid_fixture.h"

#include <gtest/gtest.h>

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
                      "  \"body_extraction\": {\n    \"poses\": 2,\n"),
            0u)
      << dump;
  EXPECT_EQ(dump.find("\"sift_matching\""), std::string::npos);  // no match counts
  EXPECT_EQ(dump.find("\"jacobian\""), std::string::npos);       // no grid, no learning probes
  EXPECT_NE(dump.find("\"timing\": {"), std::string::npos);

  m.addProbe("jacobian_learning", 10);
  EXPECT_EQ(m.toJson(nullptr, 1.0).dump().find("\"jacobian\""), std::string::npos);  // still no grid
  const auto grid = ev::test::twoByTwoGrid();
  EXPECT_NE(m.toJson(&grid, 1.0).dump().find("\"jacobian\": {\n    \"cells\": 4,"), std::string::npos);
}
