#include "visual_collision_learning/vision/mean_shift.h"

#include "visual_collision_learning/vision/config_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace vision = visual_collision_learning::vision;

namespace {

vision::MotionPoint point(double vx, double vy, double px, double py) {
  vision::MotionPoint p;
  p.displacement = cv::Point2d(vx, vy);
  p.position = cv::Point2d(px, py);
  return p;
}

vision::MeanShiftParams unitFlat() {
  vision::MeanShiftParams p;
  p.kernel = vision::MeanShiftKernel::kFlat;
  p.displacement_bandwidth_px = 1.0;
  p.position_bandwidth_px = 1.0;
  p.convergence_tolerance = 1e-9;
  return p;
}

}  // namespace

TEST(MeanShift, ParamsOutOfRangeNameTheParameter) {
  const std::vector<std::pair<std::function<void(vision::MeanShiftParams&)>, std::string>> cases{
      {[](vision::MeanShiftParams& p) { p.displacement_bandwidth_px = 0.0; }, "mean_shift.displacement_bandwidth_px"},
      {[](vision::MeanShiftParams& p) { p.position_bandwidth_px = -5.0; }, "mean_shift.position_bandwidth_px"},
      {[](vision::MeanShiftParams& p) { p.gaussian_support = 0.5; }, "mean_shift.gaussian_support"},
      {[](vision::MeanShiftParams& p) { p.max_iterations = 0; }, "mean_shift.max_iterations"},
      {[](vision::MeanShiftParams& p) { p.convergence_tolerance = 0.0; }, "mean_shift.convergence_tolerance"},
      {[](vision::MeanShiftParams& p) { p.merge_distance = 11.0; }, "mean_shift.merge_distance"},
      {[](vision::MeanShiftParams& p) { p.early_stop_distance = -0.1; }, "mean_shift.early_stop_distance"},
      {[](vision::MeanShiftParams& p) { p.early_stop_distance = 0.5; }, "mean_shift.early_stop_distance"},
      {[](vision::MeanShiftParams& p) { p.kernel = static_cast<vision::MeanShiftKernel>(7); }, "mean_shift.kernel"},
  };
  for (const auto& c : cases) {
    vision::MeanShiftParams p;
    c.first(p);
    try {
      vision::MeanShift ms(p);
      ADD_FAILURE() << "no exception for " << c.second;
    } catch (const vision::ConfigError& e) {
      EXPECT_EQ(e.parameter(), c.second) << e.what();
    }
  }
}

TEST(MeanShift, EmptyInputGivesNoClusters) {
  const vision::MeanShiftResult r = vision::MeanShift().cluster({});
  EXPECT_TRUE(r.modes.empty());
  EXPECT_TRUE(r.labels.empty());
}

TEST(MeanShift, OnePointIsItsOwnMode) {
  const vision::MeanShiftResult r = vision::MeanShift().cluster({point(3, -4, 100, 200)});
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_EQ(r.labels, std::vector<int>{0});
  EXPECT_EQ(r.cluster_sizes, std::vector<int>{1});
  EXPECT_DOUBLE_EQ(r.modes[0].displacement.x, 3.0);
  EXPECT_DOUBLE_EQ(r.modes[0].displacement.y, -4.0);
  EXPECT_DOUBLE_EQ(r.modes[0].position.x, 100.0);
  EXPECT_DOUBLE_EQ(r.modes[0].position.y, 200.0);
}

TEST(MeanShift, FlatKernelHandWorkedPairAndLoner) {
  // v_x = 0, 0.5, 10 (unit bandwidth): 0 and 0.5 see each other and meet at 0.25; 10 stays put.
  const vision::MeanShiftResult r =
      vision::MeanShift(unitFlat()).cluster({point(0, 0, 0, 0), point(0.5, 0, 0, 0), point(10, 0, 0, 0)});
  ASSERT_EQ(r.modes.size(), 2u);
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(r.cluster_sizes, (std::vector<int>{2, 1}));
  EXPECT_DOUBLE_EQ(r.modes[0].displacement.x, 0.25);
  EXPECT_DOUBLE_EQ(r.modes[1].displacement.x, 10.0);
}

TEST(MeanShift, FlatKernelHandWorkedChainAndGreedyMerge) {
  // v_x = 0, 0.8, 1.6 (unit bandwidth, flat):
  //   from 0:   sees {0, 0.8}      -> 0.4, then the same set: converged at 0.4
  //   from 0.8: sees all three     -> 0.8, converged at once
  //   from 1.6: sees {0.8, 1.6}    -> 1.2, then the same set: converged at 1.2
  // Merge (0.5): 0.4 starts cluster A; 0.8 is 0.4 from A's first mode -> A; 1.2 is 0.8 away -> cluster B.
  // A's mode is the mean of its converged modes, (0.4 + 0.8) / 2 = 0.6.
  const vision::MeanShiftResult r =
      vision::MeanShift(unitFlat()).cluster({point(0, 0, 0, 0), point(0.8, 0, 0, 0), point(1.6, 0, 0, 0)});
  ASSERT_EQ(r.modes.size(), 2u);
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 1}));
  EXPECT_NEAR(r.modes[0].displacement.x, 0.6, 1e-12);
  EXPECT_NEAR(r.modes[1].displacement.x, 1.2, 1e-12);
}

TEST(MeanShift, DisplacementAndPositionHaveSeparateBandwidths) {
  // A and B: same displacement, 30 px apart. C: 10 px from A but moving 5 px.
  const std::vector<vision::MotionPoint> points{point(0, 0, 0, 0), point(0, 0, 30, 0), point(5, 0, 10, 0)};
  vision::MeanShiftParams wide_position = unitFlat();
  wide_position.displacement_bandwidth_px = 1.0;
  wide_position.position_bandwidth_px = 100.0;  // scaled: A = 0, B = 0.3, C = (5, 0.1): A and B meet
  const vision::MeanShiftResult a = vision::MeanShift(wide_position).cluster(points);
  ASSERT_EQ(a.modes.size(), 2u);
  EXPECT_EQ(a.labels, (std::vector<int>{0, 0, 1}));
  EXPECT_NEAR(a.modes[0].position.x, 15.0, 1e-9);
  EXPECT_NEAR(a.modes[0].displacement.x, 0.0, 1e-12);
  EXPECT_NEAR(a.modes[1].displacement.x, 5.0, 1e-12);

  vision::MeanShiftParams wide_displacement = unitFlat();
  wide_displacement.displacement_bandwidth_px = 10.0;
  wide_displacement.position_bandwidth_px = 1.0;  // positions 10 and 30 px apart: all three apart
  EXPECT_EQ(vision::MeanShift(wide_displacement).cluster(points).modes.size(), 3u);

  vision::MeanShiftParams wide_both = unitFlat();
  wide_both.displacement_bandwidth_px = 10.0;
  wide_both.position_bandwidth_px = 100.0;  // scaled: A = (0, 0), B = (0, 0.3), C = (0.5, 0.1): one cluster
  const vision::MeanShiftResult c = vision::MeanShift(wide_both).cluster(points);
  ASSERT_EQ(c.modes.size(), 1u);
  EXPECT_NEAR(c.modes[0].position.x, 40.0 / 3.0, 1e-9);
  EXPECT_NEAR(c.modes[0].displacement.x, 5.0 / 3.0, 1e-9);
}

TEST(MeanShift, GaussianKernelMergesCloseAndSeparatesFarPairs) {
  vision::MeanShiftParams p;
  p.kernel = vision::MeanShiftKernel::kGaussian;
  p.displacement_bandwidth_px = 1.0;
  p.position_bandwidth_px = 1.0;
  p.convergence_tolerance = 1e-9;
  p.max_iterations = 10000;
  // +-0.5 sigma: the density of two Gaussians 1 sigma apart is unimodal, the mode at 0.
  const vision::MeanShiftResult close = vision::MeanShift(p).cluster({point(-0.5, 0, 0, 0), point(0.5, 0, 0, 0)});
  ASSERT_EQ(close.modes.size(), 1u);
  EXPECT_NEAR(close.modes[0].displacement.x, 0.0, 1e-6);
  // +-1.5 sigma: bimodal; the mode y satisfies y = 1.5 tanh(1.5 y), i.e. y = 1.46324 (fixed point).
  const vision::MeanShiftResult far = vision::MeanShift(p).cluster({point(-1.5, 0, 0, 0), point(1.5, 0, 0, 0)});
  ASSERT_EQ(far.modes.size(), 2u);
  EXPECT_NEAR(far.modes[0].displacement.x, -1.46324, 1e-4);
  EXPECT_NEAR(far.modes[1].displacement.x, 1.46324, 1e-4);
}

TEST(MeanShift, SyntheticBlobsGiveTheKnownModes) {
  // Three blobs in R^4 of 300 points each: two static patches of background and one moving patch.
  struct Blob {
    cv::Point2d v, p;
  };
  const std::vector<Blob> blobs{{{0, 0}, {100, 100}}, {{0, 0}, {500, 300}}, {{8, -3}, {300, 200}}};
  cv::RNG rng(12345);
  std::vector<vision::MotionPoint> points;
  std::vector<int> truth;
  for (int k = 0; k < 300; ++k) {
    for (int b = 0; b < 3; ++b) {
      points.push_back(point(blobs[b].v.x + rng.gaussian(0.4), blobs[b].v.y + rng.gaussian(0.4),
                             blobs[b].p.x + rng.gaussian(15.0), blobs[b].p.y + rng.gaussian(15.0)));
      truth.push_back(b);
    }
  }
  for (const auto kernel : {vision::MeanShiftKernel::kGaussian, vision::MeanShiftKernel::kFlat}) {
    for (const double early_stop : {0.0, 0.05}) {
      vision::MeanShiftParams p;  // defaults: h_v = 1.5 px, h_p = 50 px
      p.kernel = kernel;
      p.early_stop_distance = early_stop;
      const vision::MeanShiftResult r = vision::MeanShift(p).cluster(points);
      ASSERT_EQ(r.modes.size(), 3u) << "kernel " << static_cast<int>(kernel) << " early stop " << early_stop;
      for (int b = 0; b < 3; ++b) {
        // The cluster of the first point of blob b holds exactly blob b.
        const int c = r.labels[b];
        EXPECT_EQ(r.cluster_sizes[c], 300);
        for (std::size_t i = 0; i < points.size(); ++i) {
          EXPECT_EQ(r.labels[i] == c, truth[i] == b);
        }
        EXPECT_NEAR(r.modes[c].displacement.x, blobs[b].v.x, 0.2);
        EXPECT_NEAR(r.modes[c].displacement.y, blobs[b].v.y, 0.2);
        EXPECT_NEAR(r.modes[c].position.x, blobs[b].p.x, 5.0);
        EXPECT_NEAR(r.modes[c].position.y, blobs[b].p.y, 5.0);
      }
    }
  }
}

TEST(MeanShift, IsDeterministic) {
  cv::RNG rng(99);
  std::vector<vision::MotionPoint> points;
  for (int i = 0; i < 3000; ++i) {
    points.push_back(
        point(rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0), rng.uniform(0.0, 640.0), rng.uniform(0.0, 480.0)));
  }
  const vision::MeanShift ms;
  const vision::MeanShiftResult a = ms.cluster(points);
  const vision::MeanShiftResult b = ms.cluster(points);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.cluster_sizes, b.cluster_sizes);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t c = 0; c < a.modes.size(); ++c) {
    EXPECT_EQ(a.modes[c].displacement, b.modes[c].displacement);
    EXPECT_EQ(a.modes[c].position, b.modes[c].position);
  }
  int total = 0;
  for (std::size_t c = 0; c < a.cluster_sizes.size(); ++c) {
    total += a.cluster_sizes[c];
    if (c > 0) {
      EXPECT_GE(a.cluster_sizes[c - 1], a.cluster_sizes[c]) << "ordered by size";
    }
  }
  EXPECT_EQ(total, 3000);
}

TEST(MeanShift, NonFiniteInputThrows) {
  EXPECT_THROW(vision::MeanShift().cluster({point(0, 0, 0, 0), point(std::nan(""), 0, 0, 0)}), std::invalid_argument);
}
