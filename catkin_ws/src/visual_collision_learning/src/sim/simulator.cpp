#include "visual_collision_learning/sim/simulator.h"

#include "visual_collision_learning/sim/texture_generator.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace visual_collision_learning {
namespace sim {
namespace {

constexpr double kTextureTileMetres = 0.4;  // one texture tile covers 40 cm of every arm/obstacle surface

// Palettes: a muted table, a blue first link, a green-yellow second link, warm obstacles.
const TexturePalette kBackgroundPalette{cv::Vec3b(150, 140, 120), 60, 1.6};
const TexturePalette kBasePalette{cv::Vec3b(70, 70, 75), 50, 1.0};
const TexturePalette kLink1Palette{cv::Vec3b(60, 110, 200), 90, 2.0};
const TexturePalette kLink2Palette{cv::Vec3b(120, 200, 70), 90, 2.0};
const TexturePalette kObstaclePalette{cv::Vec3b(215, 80, 50), 60, 1.2};
// textures/arm: sparse — a nearly plain link with a few contrasting marks, ~20-40 SIFT keypoints a link in the default
// camera instead of hundreds: what a real arm's plastic or metal gives (the paper's hand had about 30).
const TexturePalette kSparseLink1Palette{cv::Vec3b(60, 110, 200), 90, 0.12, 4};
const TexturePalette kSparseLink2Palette{cv::Vec3b(120, 200, 70), 90, 0.12, 4};

const TexturePalette& linkPalette(const SceneConfig& config, int link) {
  if (config.arm_texture == ArmTexture::kSparse) return link == 1 ? kSparseLink1Palette : kSparseLink2Palette;
  return link == 1 ? kLink1Palette : kLink2Palette;
}

std::string jointText(const JointVector& q) {
  std::ostringstream s;
  s << "(" << q[0] << ", " << q[1] << ")";
  return s.str();
}

}  // namespace

void StereoFrame::allocate(int width, int height) {
  left_rgb.create(height, width, CV_8UC3);
  right_rgb.create(height, width, CV_8UC3);
  depth.create(height, width, CV_32FC1);
  labels.create(height, width, CV_8UC1);
}

Simulator::Simulator(const SceneConfig& config) : config_(config), kinematics_(config_.arm) {
  validate(config_);
  rig_ = makeStereoRig(config_.camera);
  collision_ = std::make_unique<CollisionWorld>(kinematics_);
  q_ = JointVector(config_.arm.q_start[0], config_.arm.q_start[1]);
  std::string message;
  if (!setObstacles(config_.obstacles, &message)) throw ConfigError("obstacles", message);

  renderer_ = std::make_unique<OffscreenRenderer>(config_.camera.width, config_.camera.height);
  const int tile = static_cast<int>(std::lround(kTextureTileMetres * config_.texels_per_metre));
  const double mark_px = 0.006 * config_.texels_per_metre;  // marks of about 6 mm
  const std::uint32_t seed = config_.texture_seed;
  texture_link1_ = renderer_->addTexture(generateTexture(tile, tile, seed * 1000u + 1u, mark_px, linkPalette(config_, 1)));
  texture_link2_ = renderer_->addTexture(generateTexture(tile, tile, seed * 1000u + 2u, mark_px, linkPalette(config_, 2)));
  texture_base_ = renderer_->addTexture(generateTexture(tile, tile, seed * 1000u + 3u, mark_px, kBasePalette));
  // The background gets one unrepeated texture over its whole extent (repeats would give SIFT twins), at a
  // lower resolution: it is larger than anything else and only needs to match the pixel density.
  const double bg_texels = 0.6 * config_.texels_per_metre;
  const int bw = std::min(4096, static_cast<int>(std::lround(config_.background.size_x * bg_texels)));
  const int bh = std::min(4096, static_cast<int>(std::lround(config_.background.size_y * bg_texels)));
  texture_background_ =
      renderer_->addTexture(generateTexture(bw, bh, seed * 1000u + 4u, 0.007 * bg_texels, kBackgroundPalette));
  const std::vector<RenderBox> table{backgroundBox()};
  backdrop_left_.depth.create(config_.camera.height, config_.camera.width, CV_32FC1);
  backdrop_left_.labels.create(config_.camera.height, config_.camera.width, CV_8UC1);
  renderer_->render(table, rig_.left, backdrop_left_);
  renderer_->render(table, rig_.right, backdrop_right_);
}

Simulator::~Simulator() = default;

int Simulator::obstacleTexture(std::size_t index) {
  while (obstacle_textures_.size() <= index) {
    const int tile = static_cast<int>(std::lround(kTextureTileMetres * config_.texels_per_metre));
    const std::uint32_t seed = config_.texture_seed * 1000u + 10u + static_cast<std::uint32_t>(obstacle_textures_.size());
    // textures/obstacles: like_arm — link 2's palette and marks (another seed): features SIFT can mistake for the arm's.
    const TexturePalette& palette =
        config_.obstacle_texture == ObstacleTexture::kLikeArm ? linkPalette(config_, 2) : kObstaclePalette;
    obstacle_textures_.push_back(
        renderer_->addTexture(generateTexture(tile, tile, seed, 0.006 * config_.texels_per_metre, palette)));
  }
  return obstacle_textures_[index];
}

StepOutcome Simulator::step(const Command& command) {
  StepOutcome out;
  out.q_before = q_;
  out.q_after = q_;
  if (command.q.size() != 2) {
    out.reason = "expected 2 joint values, got " + std::to_string(command.q.size());
    return out;
  }
  for (std::size_t i = 0; i < 2; ++i) {
    if (!std::isfinite(command.q[i])) {
      out.reason = "q[" + std::to_string(i) + "] is not finite";
      return out;
    }
  }
  const JointVector requested = command.mode == Command::Mode::kRelative
                                    ? JointVector(q_ + JointVector(command.q[0], command.q[1]))
                                    : JointVector(command.q[0], command.q[1]);
  const JointVector target = kinematics_.clamp(requested);
  out.accepted = true;
  out.dq_commanded = target - q_;
  std::vector<std::string> notes;
  if ((target - requested).cwiseAbs().maxCoeff() > 1e-12) {
    out.clamped = true;
    notes.push_back("target " + jointText(requested) + " rad clamped to the joint limits: " + jointText(target));
  }

  const double longest = out.dq_commanded.cwiseAbs().maxCoeff();
  const int substeps = std::max(1, static_cast<int>(std::ceil(longest / config_.max_substep - 1e-9)));
  JointVector last_free = q_;
  for (int k = 1; k <= substeps; ++k) {
    // The last sub-step is the target itself: q + (target - q) may round 1 ulp outside the joint limits.
    const JointVector qk =
        k == substeps ? target : JointVector(q_ + out.dq_commanded * (static_cast<double>(k) / substeps));
    ++out.substeps_checked;
    const Contact contact = collision_->check(qk);
    if (contact.in_contact) {
      out.blocked = true;
      out.contact = contact;
      break;
    }
    last_free = qk;
  }
  if (out.blocked) {
    const std::string& name = collision_->obstacles()[out.contact.obstacle].name;
    if (config_.stop_at_contact) {
      out.stopped_at_contact = true;
      q_ = last_free;
      out.contact_note = "stopped at contact of link" + std::to_string(out.contact.link + 1) + " with " + name;
    } else {
      out.contact_note = "blocked: link" + std::to_string(out.contact.link + 1) + " would hit " + name;
    }
  } else {
    q_ = last_free;
  }
  out.q_after = q_;
  for (std::size_t i = 0; i < notes.size(); ++i) out.reason += (i ? "; " : "") + notes[i];
  return out;
}

bool Simulator::setObstacles(const std::vector<Box>& obstacles, std::string* message) {
  try {
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      validateBox(obstacles[i], "obstacles[" + std::to_string(i) + "]", config_.background.z);
    }
  } catch (const ConfigError& e) {
    if (message) *message = e.what();
    return false;
  }
  const std::vector<Box> previous = collision_->obstacles();
  collision_->setObstacles(obstacles);
  const Contact contact = collision_->check(q_);
  if (contact.in_contact) {
    if (message) {
      *message = "obstacle '" + obstacles[contact.obstacle].name + "' overlaps link" + std::to_string(contact.link + 1) +
                 " at the current posture " + jointText(q_) + " rad; obstacles unchanged";
    }
    collision_->setObstacles(previous);
    return false;
  }
  if (message) *message = "set " + std::to_string(obstacles.size()) + " obstacle(s)";
  return true;
}

RenderBox Simulator::backgroundBox() const {
  const BackgroundConfig& bg = config_.background;
  RenderBox background;
  background.pose.translation() = Eigen::Vector3d(bg.center_x, bg.center_y, bg.z - 0.005);
  background.size = Eigen::Vector3d(bg.size_x, bg.size_y, 0.01);
  background.texture = texture_background_;
  background.texture_extent = Eigen::Vector2d(bg.size_x, bg.size_y);
  background.label = kLabelBackground;
  return background;
}

std::vector<RenderBox> Simulator::foregroundBoxes() const {
  const BackgroundConfig& bg = config_.background;
  std::vector<RenderBox> boxes;
  RenderBox base;
  const double base_top = -0.5 * config_.arm.link_thickness[0];
  base.pose.translation() = Eigen::Vector3d(0, 0, 0.5 * (bg.z + base_top));
  base.size = Eigen::Vector3d(config_.arm.base_size, config_.arm.base_size, base_top - bg.z);
  base.texture = texture_base_;
  base.texture_extent = Eigen::Vector2d(kTextureTileMetres, kTextureTileMetres);
  base.label = kLabelBackground;
  boxes.push_back(base);

  for (int i = 0; i < 2; ++i) {
    RenderBox link;
    link.pose = kinematics_.linkBoxPose(q_, i);
    link.size = kinematics_.linkBoxSize(i);
    link.texture = i == 0 ? texture_link1_ : texture_link2_;
    link.texture_extent = Eigen::Vector2d(kTextureTileMetres, kTextureTileMetres);
    link.label = i == 0 ? kLabelLink1 : kLabelLink2;
    boxes.push_back(link);
  }
  const std::vector<Box>& obstacles = collision_->obstacles();
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    RenderBox box;
    box.pose = obstacles[i].pose;
    box.size = obstacles[i].size;
    box.texture = obstacle_textures_[i];
    box.texture_extent = Eigen::Vector2d(kTextureTileMetres, kTextureTileMetres);
    box.label = static_cast<std::uint8_t>(std::min<std::size_t>(255, kLabelObstacleBase + i));
    boxes.push_back(box);
  }
  return boxes;
}

void Simulator::addNoise(cv::Mat& rgb, std::uint64_t stream) {
  if (config_.pixel_noise_stddev <= 0.0) return;
  // A fresh generator per image from (seed, frame, camera): the same run gives the same bytes.
  cv::RNG rng(static_cast<std::uint64_t>(config_.noise_seed) * 0x9E3779B97F4A7C15ull + stream + 1);
  cv::Mat noise(rgb.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, config_.pixel_noise_stddev);
  cv::Mat sum;
  cv::add(rgb, noise, sum, cv::noArray(), CV_16SC3);
  sum.convertTo(rgb, CV_8UC3);
}

void Simulator::render(StereoFrame& frame) {
  renderLeft(frame);
  renderRight(frame);
}

void Simulator::renderLeft(StereoFrame& frame) {
  if (right_pending_) throw std::logic_error("Simulator::renderLeft: the last frame's renderRight() has not run");
  for (std::size_t i = 0; i < collision_->obstacles().size(); ++i) obstacleTexture(i);
  // The table never moves: it was rendered once per camera, and only what stands on it is drawn now.
  RenderTarget left{frame.left_rgb, frame.depth, frame.labels};
  if (left.depth.empty()) left.depth.create(rig_.left.height, rig_.left.width, CV_32FC1);
  if (left.labels.empty()) left.labels.create(rig_.left.height, rig_.left.width, CV_8UC1);
  renderer_->render(foregroundBoxes(), rig_.left, left, &backdrop_left_);
  frame.left_rgb = left.rgb;
  frame.depth = left.depth;
  frame.labels = left.labels;
  addNoise(frame.left_rgb, 2 * frames_rendered_);
  right_pending_ = true;
}

void Simulator::renderRight(StereoFrame& frame) {
  if (!right_pending_) throw std::logic_error("Simulator::renderRight: no renderLeft() before it");
  right_pending_ = false;  // whatever happens next, the next frame starts with renderLeft()
  RenderTarget right{frame.right_rgb, cv::Mat(), cv::Mat()};
  renderer_->render(foregroundBoxes(), rig_.right, right, &backdrop_right_);
  frame.right_rgb = right.rgb;
  ++frames_rendered_;  // first: a failed right render must not make the next left one repeat this noise
  addNoise(frame.right_rgb, 2 * frames_rendered_ - 1);
}

}  // namespace sim
}  // namespace visual_collision_learning
