#include "../../src/nodelets/collision_conversions.h"

#include <gtest/gtest.h>

#include <boost/make_shared.hpp>

#include <cmath>
#include <cstring>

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

namespace {

sensor_msgs::CameraInfo info(std::uint32_t width, std::uint32_t height) {
  sensor_msgs::CameraInfo c;
  c.width = width;
  c.height = height;
  c.K = {400.0, 0.0, 1.5, 0.0, 410.0, 1.0, 0.0, 0.0, 1.0};
  return c;
}

}  // namespace

TEST(CollisionConversions, DepthInMetresOrMillimetresWithTheCameraIntrinsics) {
  sensor_msgs::Image m;
  m.width = 3;
  m.height = 2;
  m.encoding = "32FC1";
  m.step = 16;  // rows padded to 4 floats
  const float rows[2][4] = {{0.9f, 1.0f, std::nanf(""), 7.0f}, {1.1f, 1.2f, 1.3f, 7.0f}};
  m.data.resize(32);
  std::memcpy(m.data.data(), rows, 32);
  const vcl::collision::DepthImage d = vcl::toDepthImage(m, info(3, 2));
  EXPECT_EQ(d.width, 3);
  EXPECT_FLOAT_EQ(d.depth_m[0], 0.9f);
  EXPECT_TRUE(std::isnan(d.depth_m[2]));
  EXPECT_FLOAT_EQ(d.depth_m[3], 1.1f);  // the padding skipped
  EXPECT_EQ(d.depth_m.size(), 6u);
  EXPECT_EQ(d.fx, 400.0);
  EXPECT_EQ(d.fy, 410.0);
  EXPECT_EQ(d.cx, 1.5);
  EXPECT_EQ(d.cy, 1.0);

  m.encoding = "16UC1";  // an RGB-D camera's millimetres; 0: no measurement
  m.step = 6;
  const std::uint16_t mm[6] = {900, 0, 1000, 1100, 1200, 1300};
  m.data.resize(12);
  std::memcpy(m.data.data(), mm, 12);
  const vcl::collision::DepthImage d16 = vcl::toDepthImage(m, info(3, 2));
  EXPECT_FLOAT_EQ(d16.depth_m[0], 0.9f);
  EXPECT_TRUE(std::isnan(d16.depth_m[1]));
  EXPECT_FLOAT_EQ(d16.depth_m[5], 1.3f);
}

TEST(CollisionConversions, UnusableDepthIsRefusedNamingWhy) {
  sensor_msgs::Image m;
  m.width = 3;
  m.height = 2;
  m.encoding = "rgb8";
  m.step = 9;
  m.data.resize(18);
  const auto refused = [&](const sensor_msgs::CameraInfo& c, const std::string& what) {
    try {
      vcl::toDepthImage(m, c);
      ADD_FAILURE() << "accepted; expected: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(info(3, 2), "depth encoding 'rgb8'");
  m.encoding = "32FC1";
  m.step = 12;
  m.data.resize(20);
  refused(info(3, 2), "holds 20 bytes");
  m.data.resize(24);
  refused(info(4, 2), "but camera_info 4 x 2");
  sensor_msgs::CameraInfo no_k = info(3, 2);
  no_k.K[0] = 0.0;
  refused(no_k, "focal lengths");
}

TEST(CollisionConversions, EveryRecognisersVerdictAndScoreInTheDefaultsOrder) {
  vcl::collision::StepReport report;
  vcl::collision::Recognition geometric, paper;
  geometric.recognizer = "geometric";
  geometric.collision = true;
  geometric.score = 0.004;
  geometric.positions_px = {Eigen::Vector2d(3, 4)};
  paper.recognizer = "paper";
  paper.score = 1.0;
  report.recognitions = {geometric, paper};
  std_msgs::Header header;
  const vcl::CollisionStatePtr m = vcl::toCollisionState(report, header, 5);
  EXPECT_EQ(m->recognizer, "geometric");
  EXPECT_TRUE(m->collision);
  ASSERT_EQ(m->collision_features.size(), 1u);
  EXPECT_EQ(m->recognizer_names, (std::vector<std::string>{"geometric", "paper"}));
  EXPECT_EQ(m->recognizer_collision, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(m->recognizer_score, (std::vector<double>{0.004, 1.0}));
}

TEST(CollisionConversions, TheNearestImageWithinTheToleranceIsTheFramesDepth) {
  const auto at = [](int ms) { return ros::Time(10, static_cast<std::uint32_t>(ms) * 1000000u); };
  vcl::ImageBuffer buffer(4);
  for (int ms : {0, 40, 100}) {
    auto m = boost::make_shared<sensor_msgs::Image>();
    m->header.stamp = at(ms);
    buffer.put(m);
  }
  const auto ms = [](int n) { return ros::Duration(0, static_cast<std::int32_t>(n) * 1000000); };
  EXPECT_EQ(buffer.nearest(at(30), ms(0)), nullptr);
  EXPECT_EQ(buffer.nearest(at(40), ms(0))->header.stamp, at(40));
  EXPECT_EQ(buffer.nearest(at(30), ms(20))->header.stamp, at(40));
  EXPECT_EQ(buffer.nearest(at(70), ms(50))->header.stamp, at(40));  // 30 ms either side: the earlier
  EXPECT_EQ(buffer.nearest(at(200), ms(50)), nullptr);
}
