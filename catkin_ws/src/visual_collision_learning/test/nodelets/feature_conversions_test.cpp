#include "../../src/nodelets/feature_conversions.h"
#include "../../src/nodelets/jacobian_conversions.h"

#include <gtest/gtest.h>

namespace vcl = visual_collision_learning;

TEST(FeatureConversions, RoundTripIsExact) {
  vcl::vision::FeatureSet set;
  set.keypoints = {{1.5f, 2.5f, 3.0f, 45.0f, 0.02f, 257}, {10.0f, 20.0f, 5.5f, -1.0f, 0.1f, -1}};
  set.descriptors = cv::Mat(2, 128, CV_32F);
  for (int i = 0; i < 256; ++i) set.descriptors.at<float>(i / 128, i % 128) = static_cast<float>(i) * 0.5f;
  vcl::FeatureFrame msg;
  vcl::toMessage(set, msg);
  EXPECT_EQ(msg.descriptor_size, 128u);
  ASSERT_EQ(msg.descriptors.size(), 256u);
  const vcl::vision::FeatureSet back = vcl::fromMessage(msg);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.keypoints[0].x, 1.5f);
  EXPECT_EQ(back.keypoints[0].octave, 257);
  EXPECT_EQ(back.keypoints[1].angle, -1.0f);
  EXPECT_EQ(cv::norm(back.descriptors, set.descriptors, cv::NORM_INF), 0.0);
}

TEST(FeatureConversions, EmptySetRoundTrips) {
  vcl::FeatureFrame msg;
  vcl::toMessage(vcl::vision::FeatureSet(), msg);
  const vcl::vision::FeatureSet back = vcl::fromMessage(msg);
  EXPECT_TRUE(back.empty());
  EXPECT_EQ(back.descriptors.cols, 128);
}

TEST(FeatureConversions, InconsistentMessageIsRefusedWithAReason) {
  vcl::FeatureFrame msg;
  msg.keypoints.resize(2);
  msg.descriptor_size = 128;
  msg.descriptors.resize(128);  // one row short
  try {
    vcl::fromMessage(msg);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("128 descriptor values for 2 keypoints"), std::string::npos);
  }
}

TEST(FeatureConversions, BodyResultToMessage) {
  vcl::vision::BodyResult body;
  body.found = true;
  body.position = {12.5, 7.25};
  body.member_indices = {3, 5};
  body.mean_displacement_norm_px = 4.5;
  body.mean_displacement_px = {3.0, -2.5};
  body.matched_count = 10;
  body.unmatched_count = 2;
  body.unmatched_after_indices = {0, 9};
  vcl::BodyObservation msg;
  vcl::toMessage(body, msg);
  EXPECT_TRUE(msg.found);
  EXPECT_DOUBLE_EQ(msg.position.x, 12.5);
  EXPECT_DOUBLE_EQ(msg.displacement.x, 3.0);
  EXPECT_DOUBLE_EQ(msg.displacement.y, -2.5);
  EXPECT_EQ(msg.members, (std::vector<std::uint32_t>{3, 5}));
  EXPECT_EQ(msg.unmatched_indices, (std::vector<std::uint32_t>{0, 9}));
  EXPECT_EQ(msg.matched, 10u);
}

TEST(JacobianConversions, RoundTripIsExactAndSizesAreChecked) {
  vcl::jacobian::JacobianGridSpec spec;
  spec.n1 = 2;
  spec.n2 = 3;
  vcl::jacobian::JacobianGrid grid(spec);
  vcl::jacobian::JacobianCell cell;
  cell.J << 1.5, -2.25, 3.0, 0.125;
  cell.valid = true;
  cell.residual_rms_px = 0.5;
  cell.samples = 4;
  cell.condition = 2.0;
  grid.setCell(1, 2, cell);
  vcl::JacobianGrid msg;
  vcl::toMessage(grid, msg);
  EXPECT_EQ(msg.J.size(), 24u);
  EXPECT_EQ(msg.J[4 * 5 + 1], -2.25);
  const vcl::jacobian::JacobianGrid back = vcl::fromMessage(msg);
  EXPECT_EQ(back.cell(1, 2).J, cell.J);
  EXPECT_TRUE(back.cell(1, 2).valid);
  EXPECT_FALSE(back.cell(0, 0).valid);
  EXPECT_EQ(back.cell(1, 2).samples, 4);
  msg.valid.pop_back();
  EXPECT_THROW(vcl::fromMessage(msg), std::invalid_argument);
}
