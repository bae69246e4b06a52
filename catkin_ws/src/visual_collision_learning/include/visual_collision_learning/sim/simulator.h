#pragma once

#include "visual_collision_learning/sim/arm_kinematics.h"
#include "visual_collision_learning/sim/collision_world.h"
#include "visual_collision_learning/sim/offscreen_renderer.h"
#include "visual_collision_learning/sim/pinhole_camera.h"
#include "visual_collision_learning/sim/scene_config.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace sim {

/// A motor command as the simulator takes it.
struct Command {
  enum class Mode { kRelative, kAbsolute };
  Mode mode = Mode::kRelative;
  std::vector<double> q;  ///< [rad]: displacement (relative) or posture (absolute)
};

/// What one command did.
struct StepOutcome {
  bool accepted = false;    ///< false: refused (NaN, wrong size, ...), nothing moved
  std::string reason;       ///< why refused, or what was clamped: what a real arm's driver can say (arm/step)
  std::string contact_note; ///< ground truth: which link hit which obstacle, stopped or blocked; empty if free
  JointVector q_before = JointVector::Zero();
  JointVector q_after = JointVector::Zero();
  JointVector dq_commanded = JointVector::Zero();  ///< after clamping the target to the limits
  bool clamped = false;
  bool blocked = false;             ///< a sub-step hit an obstacle
  bool stopped_at_contact = false;  ///< blocked, and the arm moved up to the last free sub-step
  Contact contact;                  ///< the first contact met, when blocked
  int substeps_checked = 0;
};

/// One rendered stereo frame. Allocate with allocate() or hand in caller-owned buffers.
struct StereoFrame {
  cv::Mat left_rgb;   ///< CV_8UC3
  cv::Mat right_rgb;  ///< CV_8UC3
  cv::Mat depth;      ///< CV_32FC1, left optical frame, metres
  cv::Mat labels;     ///< CV_8UC1, left camera: 0 background/base, 1 link 1, 2 link 2, 10+i obstacle i
  void allocate(int width, int height);
};

/// Label values of the ground-truth label image.
enum Label : std::uint8_t { kLabelBackground = 0, kLabelLink1 = 1, kLabelLink2 = 2, kLabelObstacleBase = 10 };

/// The simulated world: kinematics, Bullet collision checks along the commanded path, OSMesa stereo
/// rendering. Not thread-safe: call from one thread at a time (any thread; see OffscreenRenderer).
class Simulator {
 public:
  /// Validates the config (throws ConfigError naming the parameter) and builds the world.
  explicit Simulator(const SceneConfig& config);
  ~Simulator();

  /// Moves the arm along the commanded joint path in sub-steps of at most max_substep, each checked
  /// with Bullet. Blocked: q stays (or the last free sub-step with stop_at_contact). Never throws.
  StepOutcome step(const Command& command);

  /// Replaces the obstacles. Refuses (returns false, message says why) a placement that is invalid or
  /// overlaps the arm's current posture; the old obstacles then stay.
  bool setObstacles(const std::vector<Box>& obstacles, std::string* message);

  /// Renders both cameras, depth and labels for the current posture: renderLeft() then renderRight().
  void render(StereoFrame& frame);
  /// The first half of render(): the left camera with its depth and labels (what the learners read), so that it
  /// can be handed on before the right camera is drawn. renderRight() must follow, on the same frame, with no
  /// other call between. @throws std::logic_error when the last renderLeft() is still waiting for it.
  void renderLeft(StereoFrame& frame);
  /// The second half: the right camera; counts the frame. @throws std::logic_error without a renderLeft() before.
  void renderRight(StereoFrame& frame);

  const JointVector& q() const { return q_; }
  ArmPoses poses() const { return kinematics_.poses(q_); }
  const StereoRig& rig() const { return rig_; }
  const SceneConfig& config() const { return config_; }
  const std::vector<Box>& obstacles() const { return collision_->obstacles(); }
  /// Least distance [m] between the arm and each obstacle at the current posture (CollisionWorld::distances).
  std::vector<double> obstacleDistances() const { return collision_->distances(q_); }
  std::uint64_t framesRendered() const { return frames_rendered_; }

 private:
  RenderBox backgroundBox() const;
  std::vector<RenderBox> foregroundBoxes() const;
  void addNoise(cv::Mat& rgb, std::uint64_t stream);
  int obstacleTexture(std::size_t index);

  SceneConfig config_;
  ArmKinematics kinematics_;
  StereoRig rig_;
  std::unique_ptr<CollisionWorld> collision_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  JointVector q_;
  int texture_base_ = -1, texture_link1_ = -1, texture_link2_ = -1, texture_background_ = -1;
  std::vector<int> obstacle_textures_;
  RenderTarget backdrop_left_, backdrop_right_;  // the table alone, rendered once per camera
  std::uint64_t frames_rendered_ = 0;
  bool right_pending_ = false;  // renderLeft() done, renderRight() not yet
};

}  // namespace sim
}  // namespace visual_collision_learning
