#include "../../src/nodelets/feature_conversions.h"
#include "../../src/nodelets/jacobian_conversions.h"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(FeatureConversions, AnotherDescriptorWidthIsRefused) {
  vcl::FeatureFrame msg;
  msg.keypoints.resize(2);
  msg.descriptor_size = 64;  // SURF's, say: consistent with itself, not comparable with SIFT's models
  msg.descriptors.resize(128);
  try {
    vcl::fromMessage(msg);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("descriptor_size is 64, SIFT's is 128"), std::string::npos) << e.what();
  }
  msg.keypoints.clear();  // an empty frame has no descriptors to compare
  msg.descriptors.clear();
  EXPECT_NO_THROW(vcl::fromMessage(msg));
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

TEST(FeatureConversions, ProbeDetectionToBodyObservationCarriesMatcherAndTime) {
  vcl::vision::ProbeDetection d;
  d.body.found = true;
  d.body.position = {100.0, 50.0};
  d.body.matched_count = 7;
  d.matcher = "plain";
  d.processing_ms = 12.5;
  vcl::BodyObservation msg;
  vcl::toMessage(d, msg);
  EXPECT_TRUE(msg.found);
  EXPECT_DOUBLE_EQ(msg.position.x, 100.0);
  EXPECT_EQ(msg.matched, 7u);
  EXPECT_EQ(msg.matcher, "plain");
  EXPECT_EQ(msg.processing_ms, 12.5);
}

TEST(FeatureConversions, MatchesRoundTripAndUnevenIndicesAreRefused) {
  vcl::vision::ProbeDetection d;
  d.matcher = "ratio_mutual";
  d.body.matches = {{0, 4, 1.5f}, {2, 1, 0.25f}, {7, 7, 3.0f}};
  vcl::FeatureMatches msg;
  msg.before_indices = {99};  // replaced, not appended to
  vcl::toMessage(d, msg);
  EXPECT_EQ(msg.matcher, "ratio_mutual");
  EXPECT_EQ(msg.before_indices, (std::vector<std::uint32_t>{0, 2, 7}));
  EXPECT_EQ(msg.after_indices, (std::vector<std::uint32_t>{4, 1, 7}));
  const std::vector<vcl::vision::Match> back = vcl::fromMessage(msg);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].before, d.body.matches[i].before);
    EXPECT_EQ(back[i].after, d.body.matches[i].after);
    EXPECT_EQ(back[i].distance, 0.0f);  // not carried by the message
  }
  msg.after_indices.pop_back();
  EXPECT_THROW(vcl::fromMessage(msg), std::invalid_argument);
}

TEST(FeatureConversions, StepResultToStepInfo) {
  vcl::StepResult msg;
  msg.id = 42;
  msg.header.stamp = ros::Time(3, 500);
  msg.accepted = true;
  msg.q_before = {0.25, 1.0};
  msg.q_after = {0.5, 0.875};
  msg.dq_commanded = {0.5, -0.125};  // blocked halfway on q1
  vcl::vision::StepInfo s = vcl::toStepInfo(msg);
  EXPECT_EQ(s.id, 42u);
  EXPECT_EQ(s.stamp_ns, 3000000500);
  EXPECT_TRUE(s.accepted);
  EXPECT_EQ(s.q_before, Eigen::Vector2d(0.25, 1.0));
  EXPECT_EQ(s.q_after, Eigen::Vector2d(0.5, 0.875));
  EXPECT_EQ(s.dq_commanded, Eigen::Vector2d(0.5, -0.125));
  // A driver that reports no commanded displacement: the motion seen stands for it.
  msg.dq_commanded.clear();
  EXPECT_EQ(vcl::toStepInfo(msg).dq_commanded, Eigen::Vector2d(0.25, -0.125));
  // Refused, or not two joints: not accepted, and no joint values.
  msg.q_after = {0.5};
  s = vcl::toStepInfo(msg);
  EXPECT_FALSE(s.accepted);
  EXPECT_EQ(s.q_before, Eigen::Vector2d::Zero());
  msg.q_after = {0.5, 0.875};
  msg.accepted = false;
  EXPECT_FALSE(vcl::toStepInfo(msg).accepted);
}

namespace {

XmlRpc::XmlRpcValue structValue() {
  XmlRpc::XmlRpcValue v;
  v.begin();  // forces TypeStruct
  return v;
}

}  // namespace

TEST(FeatureConversions, BodyDetectorConfigIsReadOverTheDefaults) {
  XmlRpc::XmlRpcValue v = structValue();
  v["matching"]["strategy"] = std::string("plain");
  v["matching"]["ratio"] = 0.7;
  v["matching"]["search_radius_px"] = 0;  // an integer is a number too
  v["mean_shift"]["kernel"] = std::string("gaussian");
  v["mean_shift"]["position_bandwidth_px"] = 40.0;
  v["min_cluster_size"] = 7;
  v["save_every"] = 3;  // the nodelet's own, left to it
  vcl::ParamReader p(v, "/body_detector");
  const vcl::vision::BodyDetectorConfig c = vcl::readBodyDetectorConfig(p);
  EXPECT_EQ(c.matching.strategy, vcl::vision::MatchStrategy::kPlain);
  EXPECT_EQ(c.matching.ratio, 0.7);
  EXPECT_EQ(c.matching.search_radius_px, 0.0);
  EXPECT_EQ(c.matching.guided, vcl::vision::MatchParams().guided);  // absent: the default
  EXPECT_EQ(c.mean_shift.kernel, vcl::vision::MeanShiftKernel::kGaussian);
  EXPECT_EQ(c.mean_shift.position_bandwidth_px, 40.0);
  EXPECT_EQ(c.mean_shift.displacement_bandwidth_px, vcl::vision::MeanShiftParams().displacement_bandwidth_px);
  EXPECT_EQ(c.min_cluster_size, 7);
  EXPECT_EQ(c.min_motion_px, 1.0);
  try {
    p.rejectUnknown();
    FAIL() << "save_every was not left unread";
  } catch (const vcl::ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "unknown parameter(s): /body_detector/save_every");
  }
}

TEST(FeatureConversions, BodyDetectorConfigErrorsNameTheParameter) {
  auto errorOf = [](XmlRpc::XmlRpcValue v) -> std::string {
    try {
      vcl::ParamReader p(v, "/body_detector");
      vcl::readBodyDetectorConfig(p);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  XmlRpc::XmlRpcValue v = structValue();
  v["mean_shift"]["kernel"] = std::string("epanechnikov");
  EXPECT_EQ(errorOf(v), "/body_detector/mean_shift/kernel: must be flat or gaussian");
  v = structValue();
  v["matching"]["ratoi"] = 0.7;
  EXPECT_EQ(errorOf(v), "unknown parameter(s): /body_detector/matching/ratoi");
  v = structValue();
  v["min_cluster_size"] = 2.5;
  EXPECT_EQ(errorOf(v), "/body_detector/min_cluster_size: must be an integer");
  v = structValue();
  v["min_cluster_size"] = 0;
  EXPECT_EQ(errorOf(v), "min_cluster_size: must be in [1, 100000], got 0");
}

TEST(JacobianConversions, PredictionRoundTripIsExactNaNIncluded) {
  vcl::jacobian::JacobianPredictionRecord r;
  r.q = {0.25, 1.5};
  r.dq = {0.0873, -0.1745};
  r.dx_observed = {8.5, -3.25};
  r.dx_batch = {8.0, -3.0};
  r.assigned = true;  // dx_online stays NaN: no online grid
  vcl::JacobianPrediction msg;
  vcl::toMessage(r, msg);
  EXPECT_EQ(msg.q[1], 1.5);
  EXPECT_EQ(msg.dx_batch[0], 8.0);
  EXPECT_TRUE(std::isnan(msg.dx_online[0]));
  EXPECT_TRUE(msg.assigned);
  const vcl::jacobian::JacobianPredictionRecord back = vcl::fromMessage(msg);
  EXPECT_EQ(back.q, r.q);
  EXPECT_EQ(back.dq, r.dq);
  EXPECT_EQ(back.dx_observed, r.dx_observed);
  EXPECT_EQ(back.dx_batch, r.dx_batch);
  EXPECT_TRUE(std::isnan(back.dx_online[0]) && std::isnan(back.dx_online[1]));
  EXPECT_TRUE(back.assigned);
}

TEST(JacobianConversions, ArrowsAreDrawnOnThePlaneOneMetreInFrontOfTheCamera) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = "left_optical";
  info.K = {600.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0};
  vcl::jacobian::JacobianArrow q1, q2;
  q1.cell = 4;
  q1.joint = 0;
  q1.from_px = {320.0, 240.0};
  q1.to_px = {380.0, 190.0};
  q2 = q1;
  q2.joint = 1;
  q2.to_px = {260.0, 340.0};
  visualization_msgs::MarkerArray msg;
  vcl::toMessage({q1, q2}, info, ros::Time(7, 0), msg);
  ASSERT_EQ(msg.markers.size(), 2u);
  const visualization_msgs::Marker& a = msg.markers[0];
  EXPECT_EQ(a.ns, "jacobian_q1");
  EXPECT_EQ(a.id, 4);
  EXPECT_EQ(a.header.frame_id, "left_optical");
  EXPECT_EQ(a.header.stamp, ros::Time(7, 0));
  EXPECT_EQ(a.type, visualization_msgs::Marker::ARROW);
  ASSERT_EQ(a.points.size(), 2u);
  // The principal point is the plane's origin; (380, 190) is (60 / 600, -50 / 500) = (0.1, -0.1) m off it.
  EXPECT_EQ(a.points[0].x, 0.0);
  EXPECT_EQ(a.points[0].y, 0.0);
  EXPECT_EQ(a.points[0].z, 1.0);
  EXPECT_DOUBLE_EQ(a.points[1].x, 0.1);
  EXPECT_DOUBLE_EQ(a.points[1].y, -0.1);
  EXPECT_EQ(a.color.r, 1.0f);
  const visualization_msgs::Marker& b = msg.markers[1];
  EXPECT_EQ(b.ns, "jacobian_q2");
  EXPECT_DOUBLE_EQ(b.points[1].x, -0.1);
  EXPECT_DOUBLE_EQ(b.points[1].y, 0.2);
  EXPECT_EQ(b.color.g, 0.9f);
  EXPECT_EQ(b.scale.x, 0.003);
}
