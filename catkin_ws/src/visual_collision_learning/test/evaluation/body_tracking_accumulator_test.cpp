#include "visual_collision_learning/evaluation/body_tracking_accumulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ev = visual_collision_learning::evaluation;

namespace {

ev::MaterialPoint point(int link, double x, double y, double z) { return {link, Eigen::Vector3d(x, y, z)}; }

}  // namespace

TEST(BodyTrackingAccumulator, ModalLinkRateSpreadAndMeanOfAKnownSet) {
  ev::BodyTrackingAccumulator acc;
  EXPECT_FALSE(acc.hasData());
  // Four points on link 2 around (0.2, 0, 0.015): +-3 mm along x, +-4 mm along y. Squared distances from the mean
  // 9, 9, 16, 16 mm^2: RMS sqrt(12.5) = 3.5355 mm.
  for (const ev::MaterialPoint& p : {point(2, 0.203, 0, 0.015), point(2, 0.197, 0, 0.015), point(2, 0.2, 0.004, 0.015),
                                     point(2, 0.2, -0.004, 0.015)}) {
    acc.addObservation(true);
    acc.addPoint(p);
  }
  acc.addObservation(true);  // on link 1: not the modal link
  acc.addPoint(point(1, 0.1, 0, 0));
  acc.addObservation(true);  // found, but off the arm (or without depth): no point, counts against
  acc.addObservation(false);  // not found: an observation, not a found one
  EXPECT_TRUE(acc.hasData());

  const ev::BodyTrackingSummary s = acc.summary();
  EXPECT_EQ(s.observations, 7);
  EXPECT_EQ(s.found, 6);
  EXPECT_EQ(s.modal_link, 2);
  EXPECT_DOUBLE_EQ(s.modal_link_rate, 4.0 / 6.0);
  EXPECT_NEAR(s.spread_mm, std::sqrt(12.5), 1e-9);
  EXPECT_NEAR((s.mean_point_in_link_m - Eigen::Vector3d(0.2, 0, 0.015)).norm(), 0.0, 1e-15);
  const auto mean = acc.meanPoint();
  ASSERT_TRUE(mean.has_value());
  EXPECT_EQ(mean->link, 2);
  EXPECT_NEAR((mean->in_link - Eigen::Vector3d(0.2, 0, 0.015)).norm(), 0.0, 1e-15);

  const std::string dump = acc.block().dump();
  EXPECT_EQ(dump.find("{\n"
                      "  \"observations\": 7,\n"
                      "  \"found\": 6,\n"
                      "  \"modal_link\": 2,\n"
                      "  \"modal_link_rate\": 0.666667,\n"
                      "  \"spread_mm\": 3.53553,\n"
                      "  \"mean_point_in_link_m\": [0.2, "),
            0u)
      << dump;
}

TEST(BodyTrackingAccumulator, NothingOnTheArmIsARateOfZeroAndNoPoint) {
  ev::BodyTrackingAccumulator acc;
  acc.addObservation(true);
  acc.addObservation(false);
  const ev::BodyTrackingSummary s = acc.summary();
  EXPECT_EQ(s.observations, 2);
  EXPECT_EQ(s.found, 1);
  EXPECT_EQ(s.modal_link, 0);
  EXPECT_EQ(s.modal_link_rate, 0.0);  // the found one is off the arm: 0 of 1, not "unknown"
  EXPECT_TRUE(std::isnan(s.spread_mm));
  EXPECT_FALSE(acc.meanPoint().has_value());
  EXPECT_EQ(acc.block().dump(),
            "{\n"
            "  \"observations\": 2,\n"
            "  \"found\": 1,\n"
            "  \"modal_link\": null,\n"
            "  \"modal_link_rate\": 0,\n"
            "  \"spread_mm\": null,\n"
            "  \"mean_point_in_link_m\": null\n"
            "}\n");
}

TEST(BodyTrackingAccumulator, NoneFoundHasNoRate) {
  ev::BodyTrackingAccumulator acc;
  acc.addObservation(false);
  EXPECT_TRUE(std::isnan(acc.summary().modal_link_rate));
  EXPECT_NE(acc.block().dump().find("\"modal_link_rate\": null"), std::string::npos);
}

TEST(BodyTrackingAccumulator, ATieGoesToLink1AndOnePointHasNoSpread) {
  ev::BodyTrackingAccumulator acc;
  acc.addObservation(true);
  acc.addPoint(point(2, 0.1, 0, 0));
  acc.addObservation(true);
  acc.addPoint(point(1, 0.25, 0.01, 0));
  const ev::BodyTrackingSummary s = acc.summary();
  EXPECT_EQ(s.modal_link, 1);
  EXPECT_DOUBLE_EQ(s.modal_link_rate, 0.5);
  EXPECT_EQ(s.spread_mm, 0.0);
  EXPECT_EQ(s.mean_point_in_link_m, Eigen::Vector3d(0.25, 0.01, 0));
}

TEST(BodyTrackingAccumulator, RefusesAPointOffBothLinks) {
  ev::BodyTrackingAccumulator acc;
  EXPECT_THROW(acc.addPoint(point(0, 0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(acc.addPoint(point(3, 0, 0, 0)), std::invalid_argument);
}
