#include "visual_collision_learning/experiment/body_acquisition_plan.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace vcl = visual_collision_learning::experiment;

TEST(BodyAcquisitionPlan, HasPProbesInsideTheRangeWithSmallSteps) {
  vcl::BodyAcquisitionParams p;
  const auto plan = vcl::makeBodyAcquisitionPlan(p);
  ASSERT_EQ(plan.size(), 116u);
  for (const auto& probe : plan) {
    for (int i = 0; i < 2; ++i) {
      EXPECT_GE(probe.posture[i], p.q_min[i] + p.max_step);
      EXPECT_LE(probe.posture[i], p.q_max[i] - p.max_step);
      // The probe stays inside the limits, so it is never clamped.
      EXPECT_GE(probe.posture[i] + probe.displacement[i], p.q_min[i]);
      EXPECT_LE(probe.posture[i] + probe.displacement[i], p.q_max[i]);
    }
    EXPECT_GE(probe.displacement.norm(), p.min_step - 1e-12);
    EXPECT_LE(probe.displacement.norm(), p.max_step + 1e-12);
  }
}

TEST(BodyAcquisitionPlan, SameSeedSamePlanOtherSeedOtherPlan) {
  vcl::BodyAcquisitionParams p;
  p.poses = 20;
  const auto a = vcl::makeBodyAcquisitionPlan(p);
  const auto b = vcl::makeBodyAcquisitionPlan(p);
  p.seed = 2;
  const auto c = vcl::makeBodyAcquisitionPlan(p);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].posture, b[i].posture);
    EXPECT_EQ(a[i].displacement, b[i].displacement);
  }
  EXPECT_NE(a[0].posture, c[0].posture);
}

TEST(BodyAcquisitionPlan, CoversTheRange) {
  vcl::BodyAcquisitionParams p;
  const auto plan = vcl::makeBodyAcquisitionPlan(p);
  double lo = 10, hi = -10;
  for (const auto& probe : plan) {
    lo = std::min(lo, probe.posture[1]);
    hi = std::max(hi, probe.posture[1]);
  }
  // 116 uniform draws over a 1.57 rad band leave gaps of a few hundredths at the ends.
  EXPECT_LT(lo, p.q_min[1] + p.max_step + 0.1);
  EXPECT_GT(hi, p.q_max[1] - p.max_step - 0.1);
}

TEST(BodyAcquisitionPlan, RejectsBadParams) {
  vcl::BodyAcquisitionParams p;
  p.poses = 0;
  EXPECT_THROW(vcl::makeBodyAcquisitionPlan(p), std::invalid_argument);
  p = vcl::BodyAcquisitionParams();
  p.min_step = 0.2;
  p.max_step = 0.1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = vcl::BodyAcquisitionParams();
  p.q_max[0] = p.q_min[0];
  EXPECT_THROW(p.validate(), std::invalid_argument);
}
