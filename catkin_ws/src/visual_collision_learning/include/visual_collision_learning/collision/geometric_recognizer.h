#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "visual_collision_learning/collision/collision_recognizer.h"
#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/collision/contact_geometry.h"

namespace visual_collision_learning {
namespace collision {

/// Parameters of GeometricRecognizer (collision.geometric.*, recognition side).
struct GeometricRecognizerConfig {
  /// A frame keypoint can be the obstacle's when it stands min_height_m above the table [m], (0, 1].
  double min_height_m = 0.01;
  /// Descriptor matches of the obstacle's features to them: distance (descriptor units) in (0, 1e4], Lowe ratio in
  /// (0, 1].
  double match_distance = 300.0;
  double ratio = 0.8;
  /// The obstacle's pose by RANSAC: iterations in [1, 100000], inliers within inlier_m [m] in (0, 0.1], at least
  /// min_inliers in [3, 100000]; a pose tilting the table's normal by more than max_tilt_deg [deg], [0, 180], is no
  /// object standing on it.
  int ransac_iterations = 300;
  double inlier_m = 0.005;
  int min_inliers = 4;
  double max_tilt_deg = 15.0;
  /// A collision when the body point lies within contact_distance_m [m] of the contact locus, (0, 1].
  double contact_distance_m = 0.012;
  /// Depth at the body point: the median within this window radius [px], [0, 10].
  int body_depth_radius_px = 2;

  /// Throws ConfigError naming the first field out of range ("collision.geometric.<field>").
  void validate() const;
};

/// Ours, from vision and depth: is the body where it was when pushes were blocked, relative to the obstacle?
///
/// Learnt (ContactGeometryLearner): the obstacle as the 3-D points of its features and the contact locus, the body
/// point at every blocked posture, in the obstacle's frame at learning. For a frame:
/// 1. its keypoints that stand above the table (depth) are matched with the obstacle's features (Lowe ratio);
/// 2. the obstacle's pose now, a rigid transform of the learnt points onto the matched ones, by seeded RANSAC (so an
///    obstacle moved or turned since learning is found where it stands);
/// 3. the body point in 3-D (depth at the body pixel) carried into the obstacle's learnt frame, and its distance to
///    the nearest locus point: a collision within contact_distance_m.
/// The descriptors only say which obstacle this is; where the arm is relative to it is geometry, so textures that
/// look alike elsewhere do not fire, and a contact is recognised where nothing new emerges (a rigid arm stopped by a
/// rigid box shows the same image before and after the blocked push).
/// Nothing is recognised without a learnt geometry, a known body, a depth image, or a pose; reason says which.
class GeometricRecognizer : public CollisionRecognizer {
 public:
  /// @throws ConfigError when config is out of range; std::invalid_argument when geometry is null.
  GeometricRecognizer(std::shared_ptr<const ContactGeometry> geometry,
                      const GeometricRecognizerConfig& config = GeometricRecognizerConfig());

  /// "geometric".
  std::string name() const override;
  /// @throws std::invalid_argument when the frame is malformed or the body position is not finite.
  Recognition recognize(const vision::FeatureSet& frame, const RecognitionContext& context) override;

  const GeometricRecognizerConfig& config() const { return config_; }

 private:
  std::shared_ptr<const ContactGeometry> geometry_;
  GeometricRecognizerConfig config_;
  std::uint64_t indexed_revision_ = 0;
  cv::Mat obstacle_descriptors_;  ///< one row per obstacle feature, for revision indexed_revision_
};

}  // namespace collision
}  // namespace visual_collision_learning
