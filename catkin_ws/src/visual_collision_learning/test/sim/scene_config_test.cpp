#include "visual_collision_learning/sim/scene_config.h"

#include "visual_collision_learning/sim/pinhole_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

using visual_collision_learning::sim::Box;
using visual_collision_learning::sim::CameraConfig;
using visual_collision_learning::sim::ConfigError;
using visual_collision_learning::sim::makeStereoRig;
using visual_collision_learning::sim::PinholeCamera;
using visual_collision_learning::sim::SceneConfig;
using visual_collision_learning::sim::StereoRig;
using visual_collision_learning::sim::validate;
using visual_collision_learning::sim::validateBox;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// Applies `change` to the default scene and expects validate() to throw a ConfigError for `parameter`.
void expectRejected(const std::function<void(SceneConfig&)>& change, const std::string& parameter) {
  SceneConfig config;
  change(config);
  try {
    validate(config);
    ADD_FAILURE() << "validate() accepted a bad " << parameter;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), parameter) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(parameter + ": ", 0), 0u) << e.what();
  }
}

Box smallBox() {
  Box box;
  box.name = "box";
  box.pose.translation() = Eigen::Vector3d(0.4, 0.4, 0.0);
  box.size = Eigen::Vector3d(0.05, 0.05, 0.1);
  return box;
}

}  // namespace

TEST(SceneConfig, DefaultsPass) {
  EXPECT_NO_THROW(validate(SceneConfig()));
}

TEST(SceneConfig, DefaultsWithAnObstaclePass) {
  SceneConfig config;
  config.obstacles.push_back(smallBox());
  EXPECT_NO_THROW(validate(config));
}

TEST(SceneConfig, ConfigErrorNamesTheParameter) {
  const ConfigError e("arm.q_max[1]", "joint range is empty");
  EXPECT_EQ(e.parameter(), "arm.q_max[1]");
  EXPECT_STREQ(e.what(), "arm.q_max[1]: joint range is empty");
}

TEST(SceneConfig, RejectsBadArm) {
  expectRejected([](SceneConfig& c) { c.arm.link_length[0] = -0.3; }, "arm.link_length[0]");
  expectRejected([](SceneConfig& c) { c.arm.link_length[1] = 0.0; }, "arm.link_length[1]");
  expectRejected([](SceneConfig& c) { c.arm.link_width[1] = kNaN; }, "arm.link_width[1]");
  expectRejected([](SceneConfig& c) { c.arm.link_thickness[0] = -0.01; }, "arm.link_thickness[0]");
  expectRejected([](SceneConfig& c) { c.arm.base_size = 0.0; }, "arm.base_size");
}

TEST(SceneConfig, RejectsBadJointRanges) {
  // q_max == q_min: an empty range.
  expectRejected([](SceneConfig& c) { c.arm.q_max[0] = c.arm.q_min[0]; }, "arm.q_max[0]");
  // q_max < q_min.
  expectRejected([](SceneConfig& c) { c.arm.q_max[1] = 0.5; }, "arm.q_max[1]");
  expectRejected([](SceneConfig& c) { c.arm.q_min[1] = kInf; }, "arm.q_min[1]");
  expectRejected([](SceneConfig& c) { c.arm.q_max[0] = kNaN; }, "arm.q_max[0]");
  // More than a full turn.
  expectRejected(
      [](SceneConfig& c) {
        c.arm.q_min[0] = -4.0;
        c.arm.q_max[0] = 3.0;
        c.arm.q_start[0] = 0.0;
      },
      "arm.q_max[0]");
}

TEST(SceneConfig, RejectsStartOutsideRange) {
  expectRejected([](SceneConfig& c) { c.arm.q_start[0] = -0.01; }, "arm.q_start[0]");
  expectRejected([](SceneConfig& c) { c.arm.q_start[1] = 2.7; }, "arm.q_start[1]");
  expectRejected([](SceneConfig& c) { c.arm.q_start[1] = kNaN; }, "arm.q_start[1]");
}

TEST(SceneConfig, AcceptsStartOnTheLimits) {
  SceneConfig config;
  config.arm.q_start = config.arm.q_min;
  EXPECT_NO_THROW(validate(config));
  config.arm.q_start = config.arm.q_max;
  EXPECT_NO_THROW(validate(config));
}

TEST(SceneConfig, RejectsBadCameraIntrinsics) {
  expectRejected([](SceneConfig& c) { c.camera.fx = kNaN; }, "camera.fx");
  expectRejected([](SceneConfig& c) { c.camera.fy = 0.0; }, "camera.fy");
  expectRejected([](SceneConfig& c) { c.camera.width = 8; }, "camera.width");
  expectRejected([](SceneConfig& c) { c.camera.height = 10000; }, "camera.height");
  expectRejected([](SceneConfig& c) { c.camera.cx = 640.0; }, "camera.cx");
  expectRejected([](SceneConfig& c) { c.camera.cy = -1.0; }, "camera.cy");
  expectRejected([](SceneConfig& c) { c.camera.cx = kInf; }, "camera.cx");
}

TEST(SceneConfig, RejectsBadCameraPlacement) {
  expectRejected([](SceneConfig& c) { c.camera.position.z() = kNaN; }, "camera.position[2]");
  expectRejected([](SceneConfig& c) { c.camera.look_at.x() = kInf; }, "camera.look_at[0]");
  expectRejected([](SceneConfig& c) { c.camera.baseline = 0.0; }, "camera.baseline");
  expectRejected([](SceneConfig& c) { c.camera.baseline = -0.1; }, "camera.baseline");
  expectRejected([](SceneConfig& c) { c.camera.near_clip = 0.0; }, "camera.near_clip");
  expectRejected([](SceneConfig& c) { c.camera.far_clip = c.camera.near_clip; }, "camera.far_clip");
  expectRejected([](SceneConfig& c) { c.camera.far_clip = 0.01; }, "camera.far_clip");
  // Degenerate frames (reported by makeStereoRig).
  expectRejected([](SceneConfig& c) { c.camera.look_at = c.camera.position; }, "camera.look_at");
  expectRejected([](SceneConfig& c) { c.camera.up = Eigen::Vector3d(0, 0, 1); }, "camera.up");
}

TEST(SceneConfig, RejectsCameraThatDoesNotSeeTheArm) {
  // Looking up, away from the arm.
  expectRejected([](SceneConfig& c) { c.camera.look_at = Eigen::Vector3d(0.12, 0.17, 2.0); }, "camera");
  // Looking down, but 2 m to the side: at 0.85 m the image covers only +-0.45 m around the axis.
  expectRejected(
      [](SceneConfig& c) {
        c.camera.position = Eigen::Vector3d(2.0, 0.17, 0.85);
        c.camera.look_at = Eigen::Vector3d(2.0, 0.17, 0.0);
      },
      "camera");
  // The far clip in front of the arm (the arm is about 0.8 m away).
  expectRejected([](SceneConfig& c) { c.camera.far_clip = 0.5; }, "camera");
}

TEST(SceneConfig, CameraErrorSaysWhichCamera) {
  SceneConfig config;
  config.camera.look_at = Eigen::Vector3d(0.12, 0.17, 2.0);
  try {
    validate(config);
    FAIL() << "accepted a camera looking away";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("does not see the arm"), std::string::npos) << e.what();
  }
}

TEST(SceneConfig, RejectsBackgroundAtOrAboveTheArm) {
  // The lowest arm surface is at -link_thickness[0] / 2 = -0.015 m.
  expectRejected([](SceneConfig& c) { c.background.z = 0.1; }, "background.z");
  expectRejected([](SceneConfig& c) { c.background.z = -0.015; }, "background.z");
  expectRejected([](SceneConfig& c) { c.background.size_x = 0.0; }, "background.size_x");
  expectRejected([](SceneConfig& c) { c.background.center_y = kNaN; }, "background.center_y");
  SceneConfig config;
  config.background.z = -0.016;
  EXPECT_NO_THROW(validate(config));
}

TEST(SceneConfig, RejectsBadObstacles) {
  expectRejected(
      [](SceneConfig& c) {
        c.obstacles.push_back(smallBox());
        c.obstacles.push_back(smallBox());
        c.obstacles[1].size.y() = 0.0;
      },
      "obstacles[1].size[1]");
  expectRejected(
      [](SceneConfig& c) {
        c.obstacles.push_back(smallBox());
        c.obstacles[0].size.z() = kNaN;
      },
      "obstacles[0].size[2]");
  expectRejected(
      [](SceneConfig& c) {
        c.obstacles.push_back(smallBox());
        c.obstacles[0].pose.translation().x() = kNaN;
      },
      "obstacles[0].position[0]");
  expectRejected(
      [](SceneConfig& c) {
        c.obstacles.push_back(smallBox());
        c.obstacles[0].pose.linear() *= 2.0;  // not a rotation
      },
      "obstacles[0].orientation");
  expectRejected([](SceneConfig& c) { c.obstacles.assign(201, smallBox()); }, "obstacles");
}

TEST(SceneConfig, RejectsBadSimulationParameters) {
  expectRejected([](SceneConfig& c) { c.max_substep = 0.0; }, "max_substep");
  expectRejected([](SceneConfig& c) { c.max_substep = 0.3; }, "max_substep");
  expectRejected([](SceneConfig& c) { c.pixel_noise_stddev = -1.0; }, "pixel_noise_stddev");
  expectRejected([](SceneConfig& c) { c.pixel_noise_stddev = kNaN; }, "pixel_noise_stddev");
  expectRejected([](SceneConfig& c) { c.texels_per_metre = 0.0; }, "texels_per_metre");
  expectRejected([](SceneConfig& c) { c.texels_per_metre = 6000.0; }, "texels_per_metre");
}

TEST(SceneConfig, ValidateBoxPrefixesTheName) {
  Box box = smallBox();
  EXPECT_NO_THROW(validateBox(box, "request.obstacles[3]"));
  box.size.x() = -0.05;
  try {
    validateBox(box, "request.obstacles[3]");
    FAIL() << "accepted a negative size";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "request.obstacles[3].size[0]");
  }
}

TEST(StereoRig, DefaultRigLooksStraightDown) {
  const StereoRig rig = makeStereoRig(CameraConfig());
  // Optical x = world +x, optical y (image down) = world -y, optical z = world -z.
  Eigen::Matrix3d r;
  r << 1, 0, 0,  //
      0, -1, 0,  //
      0, 0, -1;
  EXPECT_TRUE(rig.left.world_from_optical.linear().isApprox(r, 1e-12)) << rig.left.world_from_optical.linear();
  EXPECT_TRUE(rig.right.world_from_optical.linear().isApprox(r, 1e-12));
  EXPECT_TRUE(rig.left.world_from_optical.translation().isApprox(Eigen::Vector3d(0.12, 0.17, 0.85), 1e-12));
  // Right camera 0.10 m along the left optical x, i.e. world +x.
  EXPECT_TRUE(rig.right.world_from_optical.translation().isApprox(Eigen::Vector3d(0.22, 0.17, 0.85), 1e-12));
  EXPECT_EQ(rig.baseline, 0.10);
  EXPECT_EQ(rig.left.width, 640);
  EXPECT_EQ(rig.left.height, 480);
  EXPECT_EQ(rig.right.fx, 600.0);
  EXPECT_EQ(rig.right.cy, 239.5);
  EXPECT_EQ(rig.right.far_clip, 5.0);
}

TEST(StereoRig, RightCameraIsOffsetAlongLeftOpticalX) {
  CameraConfig config;
  config.position = Eigen::Vector3d(-0.4, 0.3, 0.9);
  config.look_at = Eigen::Vector3d(0.2, 0.1, 0.0);
  config.up = Eigen::Vector3d(0, 0, 1);
  config.baseline = 0.07;
  const StereoRig rig = makeStereoRig(config);
  const Eigen::Matrix3d r = rig.left.world_from_optical.linear();
  EXPECT_TRUE((r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(r.col(2).isApprox((config.look_at - config.position).normalized(), 1e-12));
  // World up appears up in the image: it has a negative component along optical y, none along x.
  EXPECT_LT(r.col(1).dot(config.up), 0.0);
  EXPECT_NEAR(r.col(0).dot(config.up), 0.0, 1e-12);
  const Eigen::Vector3d offset =
      rig.right.world_from_optical.translation() - rig.left.world_from_optical.translation();
  EXPECT_TRUE(offset.isApprox(0.07 * r.col(0), 1e-12)) << offset.transpose();
  EXPECT_TRUE(rig.right.world_from_optical.linear().isApprox(r, 1e-12));
  // Seen from the left camera, the right optical centre is at (baseline, 0, 0).
  const Eigen::Vector3d in_left = rig.left.world_from_optical.inverse() * rig.right.world_from_optical.translation();
  EXPECT_NEAR(in_left.x(), 0.07, 1e-12);
  EXPECT_NEAR(in_left.y(), 0.0, 1e-12);
  EXPECT_NEAR(in_left.z(), 0.0, 1e-12);
}

TEST(StereoRig, RejectsDegenerateFrames) {
  CameraConfig config;
  config.look_at = config.position;
  EXPECT_THROW(makeStereoRig(config), ConfigError);
  config = CameraConfig();
  config.up = Eigen::Vector3d(0, 0, -2);
  try {
    makeStereoRig(config);
    FAIL() << "accepted up parallel to the viewing direction";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "camera.up");
  }
}

TEST(PinholeCamera, HandComputedProjection) {
  const StereoRig rig = makeStereoRig(CameraConfig());
  // World (0.22, 0.07, 0.05) is (0.10, 0.10, 0.80) in the left optical frame:
  // u = 600 * 0.1 / 0.8 + 319.5 = 394.5, v = 600 * 0.1 / 0.8 + 239.5 = 314.5.
  const Eigen::Vector3d left = rig.left.project(Eigen::Vector3d(0.22, 0.07, 0.05));
  EXPECT_NEAR(left.x(), 394.5, 1e-9);
  EXPECT_NEAR(left.y(), 314.5, 1e-9);
  EXPECT_NEAR(left.z(), 0.80, 1e-12);
  // In the right camera the point is at optical x = 0: u = cx, and the disparity is 600 * 0.1 / 0.8 = 75 px.
  const Eigen::Vector3d right = rig.right.project(Eigen::Vector3d(0.22, 0.07, 0.05));
  EXPECT_NEAR(right.x(), 319.5, 1e-9);
  EXPECT_NEAR(right.y(), 314.5, 1e-9);
  EXPECT_NEAR(left.x() - right.x(), 75.0, 1e-9);
  // The optical centre's foot point is the principal point.
  const Eigen::Vector3d centre = rig.left.project(Eigen::Vector3d(0.12, 0.17, 0.0));
  EXPECT_NEAR(centre.x(), 319.5, 1e-9);
  EXPECT_NEAR(centre.y(), 239.5, 1e-9);
  EXPECT_NEAR(centre.z(), 0.85, 1e-12);
}

TEST(PinholeCamera, ProjectBackProjectRoundTrip) {
  CameraConfig config;
  config.position = Eigen::Vector3d(-0.3, 0.5, 1.1);
  config.look_at = Eigen::Vector3d(0.1, 0.1, 0.0);
  config.up = Eigen::Vector3d(0, 0, 1);
  config.cx = 300.25;
  config.fy = 580.0;
  const StereoRig rig = makeStereoRig(config);
  for (const PinholeCamera* camera : {&rig.left, &rig.right}) {
    for (double u : {0.0, 123.4, 319.5, 639.0}) {
      for (double v : {0.0, 77.7, 479.0}) {
        for (double depth : {0.1, 0.85, 3.0}) {
          const Eigen::Vector3d world = camera->backProject(u, v, depth);
          const Eigen::Vector3d pixel = camera->project(world);
          EXPECT_NEAR(pixel.x(), u, 1e-9);
          EXPECT_NEAR(pixel.y(), v, 1e-9);
          EXPECT_NEAR(pixel.z(), depth, 1e-12);
        }
      }
    }
  }
  const Eigen::Vector3d world(0.05, 0.2, -0.02);
  const Eigen::Vector3d pixel = rig.left.project(world);
  EXPECT_TRUE(rig.left.backProject(pixel.x(), pixel.y(), pixel.z()).isApprox(world, 1e-12));
}

TEST(PinholeCamera, InImageBounds) {
  const StereoRig rig = makeStereoRig(CameraConfig());
  const PinholeCamera& c = rig.left;
  EXPECT_TRUE(c.inImage(Eigen::Vector3d(0.0, 0.0, 1.0)));
  EXPECT_TRUE(c.inImage(Eigen::Vector3d(639.0, 479.0, 1.0)));
  EXPECT_FALSE(c.inImage(Eigen::Vector3d(-0.01, 10.0, 1.0)));
  EXPECT_FALSE(c.inImage(Eigen::Vector3d(639.01, 10.0, 1.0)));
  EXPECT_FALSE(c.inImage(Eigen::Vector3d(10.0, 479.5, 1.0)));
  EXPECT_FALSE(c.inImage(Eigen::Vector3d(10.0, 10.0, 0.05)));  // at the near clip
  EXPECT_FALSE(c.inImage(Eigen::Vector3d(10.0, 10.0, -1.0)));  // behind the camera
  EXPECT_FALSE(c.inImage(Eigen::Vector3d(10.0, 10.0, 5.0)));   // at the far clip
}

TEST(SceneConfig, RejectsABadTestBox) {
  expectRejected([](SceneConfig& c) { c.test_box.size[2] = 0.0; }, "test_box.size[2]");
  expectRejected([](SceneConfig& c) { c.test_box.size[0] = kNaN; }, "test_box.size[0]");
  expectRejected([](SceneConfig& c) { c.test_box.yaw = 2.0; }, "test_box.yaw");
  expectRejected([](SceneConfig& c) { c.test_box.yaw = kInf; }, "test_box.yaw");
  expectRejected([](SceneConfig& c) { c.test_box.place_a[1] = 1.2; }, "test_box.place_a[1]");
  expectRejected([](SceneConfig& c) { c.test_box.place_b[0] = kNaN; }, "test_box.place_b[0]");
  expectRejected([](SceneConfig& c) { c.test_box.along = 0.0; }, "test_box.along");
  expectRejected([](SceneConfig& c) { c.test_box.along = 1.5; }, "test_box.along");
  expectRejected([](SceneConfig& c) { c.test_box.gap = -0.001; }, "test_box.gap");
  expectRejected([](SceneConfig& c) { c.test_box.gap = 0.1; }, "test_box.gap");
}
