#include "visual_collision_learning/sim/offscreen_renderer.h"

#include "visual_collision_learning/sim/simulator.h"

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

using visual_collision_learning::sim::Box;
using visual_collision_learning::sim::kLabelBackground;
using visual_collision_learning::sim::kLabelLink1;
using visual_collision_learning::sim::kLabelLink2;
using visual_collision_learning::sim::kLabelObstacleBase;
using visual_collision_learning::sim::OffscreenRenderer;
using visual_collision_learning::sim::PinholeCamera;
using visual_collision_learning::sim::RenderBox;
using visual_collision_learning::sim::RenderTarget;
using visual_collision_learning::sim::SceneConfig;
using visual_collision_learning::sim::Simulator;
using visual_collision_learning::sim::StereoFrame;

namespace {

// The known scene: the default camera (0.85 m above (0.12, 0.17), looking straight down, fx = fy = 600,
// cx = 319.5, cy = 239.5, baseline 0.10 m along world +x), the arm at q = (0, 90 deg) and one obstacle.
// A world point (X, Y, Z) is seen by the left camera at depth 0.85 - Z and pixel
//   u = 600 (X - 0.12) / (0.85 - Z) + 319.5,   v = 600 (0.17 - Y) / (0.85 - Z) + 239.5,
// and by the right camera fx * baseline / depth = 60 / (0.85 - Z) pixels further left.
struct KnownPoint {
  const char* name;
  Eigen::Vector3d world;  ///< [m]
  double u, v;            ///< left pixel, worked out by hand
  double depth;           ///< [m]
  int label;
};

// Link 1 lies along +x, its top face at z = 0.015; its middle is (0.15, 0, 0.015).
const KnownPoint kLink1{"link 1", {0.15, 0.0, 0.015}, 341.057, 361.656, 0.835, kLabelLink1};
// Link 2 from joint 2 at (0.3, 0) along +y, riding on link 1, its top at z = 0.045; middle (0.3, 0.125).
const KnownPoint kLink2{"link 2", {0.30, 0.125, 0.045}, 453.661, 273.040, 0.805, kLabelLink2};
// An 8 x 8 x 10 cm obstacle centred at (-0.15, 0.30, 0): its top at z = 0.05.
const KnownPoint kObstacle{"obstacle", {-0.15, 0.30, 0.05}, 117.0, 142.0, 0.80, kLabelObstacleBase};
// The background plane at z = -0.06, away from everything else.
const KnownPoint kBackground{"background", {0.50, 0.45, -0.06}, 570.049, 54.885, 0.91, kLabelBackground};

SceneConfig knownScene() {
  SceneConfig config;
  config.arm.q_start = {{0.0, M_PI / 2}};
  Box box;
  box.name = "block";
  box.pose.translation() = Eigen::Vector3d(-0.15, 0.30, 0.0);
  box.size = Eigen::Vector3d(0.08, 0.08, 0.10);
  config.obstacles.push_back(box);
  return config;
}

cv::Point pixelOf(const KnownPoint& p) {
  return cv::Point(static_cast<int>(std::lround(p.u)), static_cast<int>(std::lround(p.v)));
}

/// Measures the horizontal shift [px] of the left-image patch around `pixel` in the right image, by normalised
/// cross-correlation along the same rows, refined to sub-pixel with a parabola through the peak.
double matchDisparity(const cv::Mat& left_rgb, const cv::Mat& right_rgb, cv::Point pixel, int half = 10,
                      int max_disparity = 120) {
  cv::Mat left_gray, right_gray;
  cv::cvtColor(left_rgb, left_gray, cv::COLOR_RGB2GRAY);
  cv::cvtColor(right_rgb, right_gray, cv::COLOR_RGB2GRAY);
  const cv::Rect patch(pixel.x - half, pixel.y - half, 2 * half + 1, 2 * half + 1);
  const int x0 = std::max(0, pixel.x - half - max_disparity);
  const cv::Rect strip(x0, pixel.y - half, pixel.x + half + 1 - x0, 2 * half + 1);
  cv::Mat score;
  cv::matchTemplate(right_gray(strip), left_gray(patch), score, cv::TM_CCOEFF_NORMED);
  cv::Point best;
  double best_score = 0;
  cv::minMaxLoc(score, nullptr, &best_score, nullptr, &best);
  EXPECT_GT(best_score, 0.9) << "no clear match for the patch at " << pixel;
  double sub = 0.0;
  if (best.x > 0 && best.x < score.cols - 1) {
    const double a = score.at<float>(0, best.x - 1), b = score.at<float>(0, best.x), c = score.at<float>(0, best.x + 1);
    if (a - 2 * b + c < 0) sub = 0.5 * (a - c) / (a - 2 * b + c);
  }
  const double right_x = x0 + best.x + sub + half;
  return pixel.x - right_x;
}

/// One frame of the known scene, rendered once for the whole suite (software rendering takes a while).
class KnownSceneTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = std::make_unique<Simulator>(knownScene());
    frame_ = std::make_unique<StereoFrame>();
    sim_->render(*frame_);
  }
  static void TearDownTestSuite() {
    frame_.reset();
    sim_.reset();
  }
  static std::unique_ptr<Simulator> sim_;
  static std::unique_ptr<StereoFrame> frame_;
};
std::unique_ptr<Simulator> KnownSceneTest::sim_;
std::unique_ptr<StereoFrame> KnownSceneTest::frame_;

}  // namespace

TEST_F(KnownSceneTest, FrameHasTheConfiguredSizeAndTypes) {
  EXPECT_EQ(frame_->left_rgb.size(), cv::Size(640, 480));
  EXPECT_EQ(frame_->left_rgb.type(), CV_8UC3);
  EXPECT_EQ(frame_->right_rgb.size(), cv::Size(640, 480));
  EXPECT_EQ(frame_->right_rgb.type(), CV_8UC3);
  EXPECT_EQ(frame_->depth.size(), cv::Size(640, 480));
  EXPECT_EQ(frame_->depth.type(), CV_32FC1);
  EXPECT_EQ(frame_->labels.size(), cv::Size(640, 480));
  EXPECT_EQ(frame_->labels.type(), CV_8UC1);
  EXPECT_EQ(sim_->framesRendered(), 1u);
}

TEST_F(KnownSceneTest, HandComputedPixelsMatchTheCamera) {
  for (const KnownPoint& p : {kLink1, kLink2, kObstacle, kBackground}) {
    const Eigen::Vector3d pixel = sim_->rig().left.project(p.world);
    EXPECT_NEAR(pixel.x(), p.u, 1e-3) << p.name;
    EXPECT_NEAR(pixel.y(), p.v, 1e-3) << p.name;
    EXPECT_NEAR(pixel.z(), p.depth, 1e-12) << p.name;
  }
  // The known points are where the kinematics put the links.
  const Eigen::Vector3d link1 = sim_->poses().link1 * Eigen::Vector3d(0.15, 0.0, 0.015);
  const Eigen::Vector3d link2 = sim_->poses().link2 * Eigen::Vector3d(0.125, 0.0, 0.045);
  EXPECT_TRUE(link1.isApprox(kLink1.world, 1e-12)) << link1.transpose();
  EXPECT_TRUE(link2.isApprox(kLink2.world, 1e-12)) << link2.transpose();
}

TEST_F(KnownSceneTest, LabelsAtKnownPoints) {
  for (const KnownPoint& p : {kLink1, kLink2, kObstacle, kBackground}) {
    EXPECT_EQ(frame_->labels.at<std::uint8_t>(pixelOf(p)), p.label) << p.name << " at " << pixelOf(p);
  }
  // The labels present are exactly background, the two links and obstacle 0.
  std::vector<int> count(256, 0);
  for (int r = 0; r < frame_->labels.rows; ++r) {
    for (int c = 0; c < frame_->labels.cols; ++c) ++count[frame_->labels.at<std::uint8_t>(r, c)];
  }
  for (int label = 0; label < 256; ++label) {
    const bool expected = label == 0 || label == 1 || label == 2 || label == 10;
    EXPECT_EQ(count[label] > 0, expected) << "label " << label << ": " << count[label] << " px";
  }
  // The obstacle's top is 8 cm x 8 cm at 0.80 m: 60 x 60 px; its sides add a little in perspective.
  EXPECT_GE(count[10], 60 * 60);
  EXPECT_LE(count[10], 80 * 80);
}

TEST_F(KnownSceneTest, DepthAtKnownPointsIsTheDistanceAlongTheOpticalAxis) {
  for (const KnownPoint& p : {kLink1, kLink2, kObstacle, kBackground}) {
    EXPECT_NEAR(frame_->depth.at<float>(pixelOf(p)), p.depth, 1e-3) << p.name;
  }
  // A flat face parallel to the image has one depth: everywhere on link 1's top face near its middle
  // (+-80 px is x in [0.039, 0.261] m, clear of the base and of link 2, which starts at x = 0.275 m).
  const cv::Point c = pixelOf(kLink1);
  for (int dv = -15; dv <= 15; dv += 5) {
    for (int du = -80; du <= 80; du += 20) {
      EXPECT_NEAR(frame_->depth.at<float>(c.y + dv, c.x + du), 0.835, 1e-3) << du << ", " << dv;
    }
  }
}

TEST_F(KnownSceneTest, DepthIsFiniteEverywhereOverTheBackground) {
  // The default background (1.6 m x 1.2 m) covers the whole view: no pixel sees nothing.
  int nan_pixels = 0;
  float deepest = 0.0f;
  for (int r = 0; r < frame_->depth.rows; ++r) {
    for (int c = 0; c < frame_->depth.cols; ++c) {
      const float d = frame_->depth.at<float>(r, c);
      if (!std::isfinite(d)) {
        ++nan_pixels;
      } else {
        deepest = std::max(deepest, d);
      }
    }
  }
  EXPECT_EQ(nan_pixels, 0);
  EXPECT_NEAR(deepest, 0.91, 1e-3);  // nothing lies below the background plane
}

TEST_F(KnownSceneTest, DisparityOfKnownPointsIsFxBaselineOverDepth) {
  // Through the rig: the same 3-D point, left u minus right u = 600 * 0.10 / depth.
  for (const KnownPoint& p : {kLink1, kLink2, kObstacle, kBackground}) {
    const Eigen::Vector3d left = sim_->rig().left.project(p.world);
    const Eigen::Vector3d right = sim_->rig().right.project(p.world);
    EXPECT_NEAR(left.x() - right.x(), 60.0 / p.depth, 1e-9) << p.name;
    EXPECT_NEAR(left.y(), right.y(), 1e-9) << p.name;
  }
  EXPECT_NEAR(60.0 / kLink1.depth, 71.856, 1e-3);
  EXPECT_NEAR(60.0 / kObstacle.depth, 75.0, 1e-12);
}

TEST_F(KnownSceneTest, RightImageShowsTheSameTextureShiftedByTheDisparity) {
  for (const KnownPoint& p : {kLink1, kLink2, kObstacle, kBackground}) {
    const double measured = matchDisparity(frame_->left_rgb, frame_->right_rgb, pixelOf(p));
    // The patch is centred on the rounded pixel, whose own depth is p.depth (flat face).
    EXPECT_NEAR(measured, 60.0 / p.depth, 1.0) << p.name;
  }
}

TEST_F(KnownSceneTest, ImageIsTexturedWithContrastOnTheArm) {
  cv::Mat gray;
  cv::cvtColor(frame_->left_rgb, gray, cv::COLOR_RGB2GRAY);
  const cv::Mat arm = (frame_->labels == kLabelLink1) | (frame_->labels == kLabelLink2);
  ASSERT_GT(cv::countNonZero(arm), 10000);
  cv::Scalar mean, stddev;
  cv::meanStdDev(gray, mean, stddev, arm);
  EXPECT_GT(stddev[0], 20.0) << "mean " << mean[0];
  cv::meanStdDev(gray, mean, stddev, frame_->labels == kLabelBackground);
  EXPECT_GT(stddev[0], 10.0) << "background mean " << mean[0];
  // And the two links are told apart by colour (blue link 1, green-yellow link 2), as the palettes say.
  const cv::Scalar link1 = cv::mean(frame_->left_rgb, frame_->labels == kLabelLink1);
  const cv::Scalar link2 = cv::mean(frame_->left_rgb, frame_->labels == kLabelLink2);
  EXPECT_GT(link1[2], link1[0]);  // more blue than red
  EXPECT_GT(link2[1], link2[2]);  // more green than blue
}

TEST_F(KnownSceneTest, SiftFindsFeaturesOnTheArm) {
  cv::Mat gray;
  cv::cvtColor(frame_->left_rgb, gray, cv::COLOR_RGB2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  cv::SIFT::create()->detect(gray, keypoints);
  int on_arm = 0;
  for (const cv::KeyPoint& k : keypoints) {
    const cv::Point p(static_cast<int>(std::lround(k.pt.x)), static_cast<int>(std::lround(k.pt.y)));
    if (p.x < 0 || p.y < 0 || p.x >= gray.cols || p.y >= gray.rows) continue;
    const int label = frame_->labels.at<std::uint8_t>(p);
    if (label == kLabelLink1 || label == kLabelLink2) ++on_arm;
  }
  EXPECT_GE(on_arm, 100) << keypoints.size() << " keypoints in all";
}

TEST(OffscreenRenderer, DepthIsNaNOnlyOutsideTheBackgroundFootprint) {
  SceneConfig config = knownScene();
  // A background smaller than the view: x in [-0.28, 0.52], y in [-0.13, 0.47] at z = -0.06.
  config.background.size_x = 0.8;
  config.background.size_y = 0.6;
  Simulator sim(config);
  StereoFrame frame;
  sim.render(frame);
  const double margin = 0.005;  // [m], about 3 px at 0.91 m
  int inside = 0, outside = 0;
  for (int r = 0; r < frame.depth.rows; ++r) {
    for (int c = 0; c < frame.depth.cols; ++c) {
      // Where the ray through this pixel meets the background plane (0.91 m down the optical axis).
      const Eigen::Vector3d p = sim.rig().left.backProject(c, r, 0.91);
      const double dx = std::abs(p.x() - 0.12) - 0.4, dy = std::abs(p.y() - 0.17) - 0.3;
      const float d = frame.depth.at<float>(r, c);
      if (dx < -margin && dy < -margin) {
        ++inside;
        EXPECT_TRUE(std::isfinite(d)) << "no depth at (" << c << ", " << r << ")";
        if (!std::isfinite(d)) return;
      } else if (dx > margin || dy > margin) {
        ++outside;
        EXPECT_TRUE(std::isnan(d)) << "depth " << d << " outside the background at (" << c << ", " << r << ")";
        EXPECT_EQ(frame.labels.at<std::uint8_t>(r, c), kLabelBackground);
        if (!std::isnan(d)) return;
      }
    }
  }
  // 0.8 m of the 0.97 m wide view, 0.6 m of the 0.73 m high one.
  EXPECT_GT(inside, 640 * 480 / 2);
  EXPECT_GT(outside, 640 * 480 / 10);
}

TEST(OffscreenRenderer, RendersIntoCallerOwnedBuffers) {
  SceneConfig config = knownScene();
  config.pixel_noise_stddev = 3.0;
  Simulator sim(config);
  StereoFrame frame;
  frame.allocate(640, 480);
  const std::vector<const uchar*> before{frame.left_rgb.data, frame.right_rgb.data, frame.depth.data,
                                         frame.labels.data};
  sim.render(frame);
  const std::vector<const uchar*> after{frame.left_rgb.data, frame.right_rgb.data, frame.depth.data,
                                        frame.labels.data};
  EXPECT_EQ(after, before);
  EXPECT_EQ(frame.labels.at<std::uint8_t>(pixelOf(kLink1)), kLabelLink1);
}

TEST(OffscreenRenderer, DrawsABoxWithItsLabel) {
  // The renderer alone: one 0.2 m cube 1 m in front of a camera at the origin looking along world +x.
  OffscreenRenderer renderer(64, 48);
  const int texture = renderer.addTexture(cv::Mat(8, 8, CV_8UC3, cv::Scalar(200, 100, 50)));
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 50.0;
  camera.cx = 31.5;
  camera.cy = 23.5;
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);  // optical x = world -y
  r.col(1) = Eigen::Vector3d(0, 0, -1);  // optical y = world -z
  r.col(2) = Eigen::Vector3d(1, 0, 0);   // optical z = world +x
  camera.world_from_optical.linear() = r;
  RenderBox box;
  box.pose.translation() = Eigen::Vector3d(1.1, 0.0, 0.0);  // front face at x = 1.0
  box.size = Eigen::Vector3d(0.2, 0.2, 0.2);
  box.texture = texture;
  box.label = 7;
  RenderTarget target;
  target.depth.create(48, 64, CV_32FC1);
  target.labels.create(48, 64, CV_8UC1);
  renderer.render({box}, camera, target);
  // The front face spans +-0.1 m at 1 m: +-5 px around the principal point, i.e. pixels 27..36 x 19..28.
  EXPECT_EQ(target.labels.at<std::uint8_t>(24, 32), 7);
  EXPECT_NEAR(target.depth.at<float>(24, 32), 1.0, 1e-3);
  EXPECT_EQ(target.labels.at<std::uint8_t>(19, 27), 7);
  EXPECT_EQ(target.labels.at<std::uint8_t>(28, 36), 7);
  EXPECT_EQ(target.labels.at<std::uint8_t>(18, 32), 0);
  EXPECT_EQ(target.labels.at<std::uint8_t>(24, 37), 0);
  EXPECT_TRUE(std::isnan(target.depth.at<float>(0, 0)));
  EXPECT_EQ(cv::countNonZero(target.labels), 10 * 10);
  // Lit texture: a red-dominant colour, nothing drawn off the box.
  const cv::Vec3b centre = target.rgb.at<cv::Vec3b>(24, 32);
  EXPECT_GT(centre[0], centre[1]);
  EXPECT_GT(centre[1], centre[2]);
  EXPECT_EQ(target.rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  // Unknown texture handles are refused.
  box.texture = 5;
  EXPECT_THROW(renderer.render({box}, camera, target), std::invalid_argument);
}

TEST(OffscreenRenderer, SameSeedsGiveIdenticalBytes) {
  Simulator a(knownScene()), b(knownScene());
  StereoFrame fa, fb;
  a.render(fa);
  b.render(fb);
  EXPECT_EQ(cv::norm(fa.left_rgb, fb.left_rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.right_rgb, fb.right_rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.labels, fb.labels, cv::NORM_INF), 0.0);
  EXPECT_EQ(std::memcmp(fa.depth.data, fb.depth.data, fa.depth.total() * fa.depth.elemSize()), 0);
}

TEST(OffscreenRenderer, LeftThenRightIsTheWholeRenderByteForByte) {
  // The simulator nodelet hands the left camera on before drawing the right: the same frames, noise included.
  SceneConfig noisy = knownScene();
  noisy.pixel_noise_stddev = 3.0;
  Simulator a(noisy), b(noisy);
  for (int frame = 0; frame < 2; ++frame) {  // the second frame: each camera's noise stream moves on
    StereoFrame fa, fb;
    a.render(fa);
    b.renderLeft(fb);
    EXPECT_EQ(cv::norm(fa.left_rgb, fb.left_rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(fa.labels, fb.labels, cv::NORM_INF), 0.0);
    EXPECT_EQ(std::memcmp(fa.depth.data, fb.depth.data, fa.depth.total() * fa.depth.elemSize()), 0);
    b.renderRight(fb);
    EXPECT_EQ(cv::norm(fa.right_rgb, fb.right_rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(a.framesRendered(), b.framesRendered());
  }
  // Out of turn: refused, and the turn is kept.
  StereoFrame f;
  EXPECT_THROW(b.renderRight(f), std::logic_error);
  b.renderLeft(f);
  EXPECT_THROW(b.renderLeft(f), std::logic_error);
  b.renderRight(f);
  EXPECT_EQ(b.framesRendered(), 3u);
}

TEST(OffscreenRenderer, RendersTheSameFromAnotherThread) {
  // The OSMesa context is released after every call, so a worker thread may render next.
  Simulator sim(knownScene());
  StereoFrame here, there;
  sim.render(here);
  std::thread worker([&sim, &there] { sim.render(there); });
  worker.join();
  EXPECT_EQ(sim.framesRendered(), 2u);
  EXPECT_EQ(cv::norm(here.left_rgb, there.left_rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(here.right_rgb, there.right_rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(here.labels, there.labels, cv::NORM_INF), 0.0);
}

TEST(OffscreenRenderer, AnotherTextureSeedGivesOtherBytesButTheSameGeometry) {
  SceneConfig other = knownScene();
  other.texture_seed = 8;
  Simulator a(knownScene()), b(other);
  StereoFrame fa, fb;
  a.render(fa);
  b.render(fb);
  cv::Mat differs;
  cv::compare(fa.left_rgb.reshape(1), fb.left_rgb.reshape(1), differs, cv::CMP_NE);
  EXPECT_GT(cv::countNonZero(differs), static_cast<int>(differs.total() / 2));
  EXPECT_GT(cv::norm(fa.right_rgb, fb.right_rgb, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(fa.labels, fb.labels, cv::NORM_INF), 0.0);
  EXPECT_EQ(std::memcmp(fa.depth.data, fb.depth.data, fa.depth.total() * fa.depth.elemSize()), 0);
}

TEST(OffscreenRenderer, PixelNoiseIsSeeded) {
  SceneConfig clean = knownScene();
  SceneConfig noisy = clean;
  noisy.pixel_noise_stddev = 5.0;
  noisy.noise_seed = 3;
  SceneConfig other_seed = noisy;
  other_seed.noise_seed = 4;
  Simulator sim_clean(clean), sim_a(noisy), sim_b(noisy), sim_c(other_seed);
  StereoFrame f_clean, fa, fb, fc;
  sim_clean.render(f_clean);
  sim_a.render(fa);
  sim_b.render(fb);
  sim_c.render(fc);
  EXPECT_EQ(cv::norm(fa.left_rgb, fb.left_rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.right_rgb, fb.right_rgb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(fa.left_rgb, fc.left_rgb, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(fa.right_rgb, fc.right_rgb, cv::NORM_L1), 0.0);
  // The noise is about the configured 5 levels (a little less where it clips at 0 or 255).
  cv::Mat diff;
  cv::subtract(fa.left_rgb, f_clean.left_rgb, diff, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(mean[0], 0.0, 0.5);
  EXPECT_NEAR(stddev[0], 5.0, 0.5);
  // Left and right get different noise; labels and depth carry none.
  cv::Mat right_diff;
  cv::subtract(fa.right_rgb, f_clean.right_rgb, right_diff, cv::noArray(), CV_32F);
  EXPECT_GT(cv::norm(diff, right_diff, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(fa.labels, f_clean.labels, cv::NORM_INF), 0.0);
  // The next frame draws fresh noise, the same in both simulators.
  StereoFrame fa2, fb2;
  sim_a.render(fa2);
  sim_b.render(fb2);
  EXPECT_EQ(cv::norm(fa2.left_rgb, fb2.left_rgb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(fa2.left_rgb, fa.left_rgb, cv::NORM_L1), 0.0);
}

namespace {

/// SIFT keypoints (OpenCV's defaults) whose pixel carries `label`, in the left image of `config`'s start posture.
int keypointsOn(const SceneConfig& config, int label) {
  Simulator sim(config);
  StereoFrame frame;
  sim.render(frame);
  cv::Mat gray;
  cv::cvtColor(frame.left_rgb, gray, cv::COLOR_RGB2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  cv::SIFT::create()->detect(gray, keypoints);
  int on = 0;
  for (const cv::KeyPoint& k : keypoints) {
    const cv::Point p(static_cast<int>(std::lround(k.pt.x)), static_cast<int>(std::lround(k.pt.y)));
    if (p.x >= 0 && p.y >= 0 && p.x < gray.cols && p.y < gray.rows) on += frame.labels.at<std::uint8_t>(p) == label;
  }
  return on;
}

}  // namespace

TEST(OffscreenRenderer, SparseArmTextureGivesAFewKeypointsALink) {
  SceneConfig config = knownScene();
  const int dense = keypointsOn(config, kLabelLink2);
  config.arm_texture = visual_collision_learning::sim::ArmTexture::kSparse;
  const int sparse = keypointsOn(config, kLabelLink2);
  RecordProperty("keypoints_dense", dense);
  RecordProperty("keypoints_sparse", sparse);
  // A real arm's plastic: tens of keypoints (the paper's hand had ~30), not the confetti's hundreds.
  EXPECT_GE(sparse, 8) << "dense " << dense;
  EXPECT_LE(sparse, 80) << "dense " << dense;
  EXPECT_GT(dense, 3 * sparse);
}

TEST(OffscreenRenderer, AnObstacleLikeTheArmWearsLink2sColours) {
  SceneConfig config = knownScene();
  config.obstacle_texture = visual_collision_learning::sim::ObstacleTexture::kLikeArm;
  Simulator sim(config);
  StereoFrame frame;
  sim.render(frame);
  const cv::Mat on_box = frame.labels == kLabelObstacleBase;
  ASSERT_GT(cv::countNonZero(on_box), 100);
  const cv::Scalar box = cv::mean(frame.left_rgb, on_box);
  const cv::Scalar link2 = cv::mean(frame.left_rgb, frame.labels == kLabelLink2);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(box[k], link2[k], 25.0) << "channel " << k;
}
