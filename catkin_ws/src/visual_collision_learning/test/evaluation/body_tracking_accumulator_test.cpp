#include "visual_collision_learning/evaluation/body_tracking_accumulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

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
  // Every point on the arm, in the order they came, link 1's among link 2's; the off-arm one has none.
  EXPECT_NE(dump.find("  \"points_mm\": [[2, 203, 0], [2, 197, 0], [2, 200, 4], [2, 200, -4], [1, 100, 0]]\n}"),
            std::string::npos)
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
            "  \"mean_point_in_link_m\": null,\n"
            "  \"points_mm\": []\n"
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

TEST(BodyTrackingAccumulator, PointsAreWrittenFromAboveInTenthsOfAMillimetre) {
  ev::BodyTrackingAccumulator acc;
  // x 12.34 mm -> 12.3, y -1.26 mm -> -1.3; x 244.61 mm -> 244.6, y 12.36 mm -> 12.4; +-0.04 mm -> 0 (not -0).
  // z is not written (a top view); the summary keeps the unrounded points.
  acc.addObservation(true);
  acc.addPoint(point(1, 0.01234, -0.00126, 0.015));
  acc.addObservation(true);
  acc.addPoint(point(2, 0.24461, 0.01236, 0.045));
  acc.addObservation(true);
  acc.addPoint(point(2, 0.00004, -0.00004, 0.045));
  const std::string dump = acc.block().dump();
  EXPECT_NE(dump.find("\"points_mm\": [[1, 12.3, -1.3], [2, 244.6, 12.4], [2, 0, 0]]\n}"), std::string::npos) << dump;
  EXPECT_NEAR(acc.summary().mean_point_in_link_m.x(), (0.24461 + 0.00004) / 2, 1e-15);
  const std::vector<ev::MaterialPoint> listed = acc.listedPoints();
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(listed[0].link, 1);
  EXPECT_EQ(listed[0].in_link, Eigen::Vector3d(0.01234, -0.00126, 0.015));  // unrounded
}

TEST(BodyTrackingAccumulator, AThousandPointsAreAllListed) {
  ev::BodyTrackingAccumulator acc;
  for (int i = 0; i < 1000; ++i) acc.addPoint(point(1, 0.001 * i, 0, 0));
  const std::vector<ev::MaterialPoint> listed = acc.listedPoints();
  ASSERT_EQ(listed.size(), 1000u);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(listed[i].in_link.x(), 0.001 * i) << i;
}

TEST(BodyTrackingAccumulator, ThousandAndOnePointsDropTheLast) {
  // floor(k 1001 / 1000) = k for k < 1000: points 0..999, point 1000 left out.
  ev::BodyTrackingAccumulator acc;
  for (int i = 0; i <= 1000; ++i) acc.addPoint(point(2, 0.001 * i, 0, 0));
  const std::vector<ev::MaterialPoint> listed = acc.listedPoints();
  ASSERT_EQ(listed.size(), 1000u);
  EXPECT_EQ(listed.front().in_link.x(), 0.0);
  EXPECT_EQ(listed.back().in_link.x(), 0.999);
}

TEST(BodyTrackingAccumulator, MoreThanAThousandPointsAreSubsampledEvenly) {
  // 2500 points, point i at x = i mm, on link 2 for the first 500, then on link 1 (2000).
  // Point k of the list is point floor(2.5 k): 0, 2, 5, 7, 10, ..., 2497.
  ev::BodyTrackingAccumulator acc;
  for (int i = 0; i < 2500; ++i) {
    acc.addObservation(true);
    acc.addPoint(point(i < 500 ? 2 : 1, 0.001 * i, 0.01, 0));
  }
  const std::vector<ev::MaterialPoint> listed = acc.listedPoints();
  ASSERT_EQ(listed.size(), 1000u);
  const auto index = [&](std::size_t k) { return static_cast<int>(std::lround(1000.0 * listed[k].in_link.x())); };
  EXPECT_EQ(index(0), 0);
  EXPECT_EQ(index(1), 2);
  EXPECT_EQ(index(2), 5);
  EXPECT_EQ(index(3), 7);
  EXPECT_EQ(index(4), 10);
  EXPECT_EQ(index(500), 1250);
  EXPECT_EQ(index(999), 2497);
  int on_link2 = 0;
  for (std::size_t k = 0; k < listed.size(); ++k) {
    if (k > 0) {
      ASSERT_GE(index(k) - index(k - 1), 2) << k;  // evenly spaced: steps of 2 and 3
      ASSERT_LE(index(k) - index(k - 1), 3) << k;
    }
    ASSERT_EQ(listed[k].link, index(k) < 500 ? 2 : 1) << k;  // each point keeps its link
    on_link2 += listed[k].link == 2;
  }
  EXPECT_EQ(on_link2, 200);  // floor(2.5 k) < 500 for k < 200: the links keep their shares, 1 in 5

  const std::string dump = acc.block().dump();
  EXPECT_NE(dump.find("\"points_mm\": [[2, 0, 10], [2, 2, 10], [2, 5, 10], [2, 7, 10], [2, 10, 10], "),
            std::string::npos)
      << dump.substr(0, 400);
  EXPECT_NE(dump.find(", [1, 2497, 10]]\n}"), std::string::npos);
  const std::string listed_json = dump.substr(dump.find("\"points_mm\""));  // the last key
  EXPECT_EQ(std::count(listed_json.begin(), listed_json.end(), '['), 1 + 1000);  // the list and its rows
  // The summary is over all 2500, not the list.
  const ev::BodyTrackingSummary s = acc.summary();
  EXPECT_EQ(s.modal_link, 1);
  EXPECT_DOUBLE_EQ(s.modal_link_rate, 0.8);
}
