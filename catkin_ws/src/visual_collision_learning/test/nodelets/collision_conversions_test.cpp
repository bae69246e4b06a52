#include "../../src/nodelets/collision_conversions.h"

#include <gtest/gtest.h>

namespace vcl = visual_collision_learning;

namespace {

vcl::BodyObservation observation(bool found) {
  vcl::BodyObservation m;
  m.id = 7;
  m.found = found;
  m.position.x = 120.0;
  m.position.y = 80.0;
  m.displacement.x = 6.0;
  m.displacement.y = -2.0;
  m.members = {3, 9};
  return m;
}

TEST(CollisionConversions, AFoundBodyGivesXOfTTheSameObservationSaw) {
  const vcl::collision::BodyReading r = vcl::toBodyReading(observation(true));
  EXPECT_EQ(r.id, 7u);
  ASSERT_TRUE(r.before_px.has_value());
  EXPECT_EQ(*r.before_px, Eigen::Vector2d(114.0, 82.0));
  EXPECT_EQ(r.members, (std::vector<int>{3, 9}));
  const vcl::collision::StepInput in = vcl::toStepInput(vcl::vision::FeatureSet(), vcl::vision::FeatureSet(),
                                                        vcl::vision::StepInfo(), r);
  ASSERT_TRUE(in.body_before.known);
  EXPECT_EQ(in.body_before.position_px, Eigen::Vector2d(114.0, 82.0));
  ASSERT_TRUE(in.body_after.known);
  EXPECT_EQ(in.body_after.position_px, Eigen::Vector2d(120.0, 80.0));
}

TEST(CollisionConversions, ABodyNotFoundLeavesXOfTToTheLearner) {
  const vcl::collision::BodyReading r = vcl::toBodyReading(observation(false));
  EXPECT_FALSE(r.before_px.has_value());
  const vcl::collision::StepInput in = vcl::toStepInput(vcl::vision::FeatureSet(), vcl::vision::FeatureSet(),
                                                        vcl::vision::StepInfo(), r);
  EXPECT_FALSE(in.body_before.known);
  EXPECT_FALSE(in.body_after.known);
}

}  // namespace
