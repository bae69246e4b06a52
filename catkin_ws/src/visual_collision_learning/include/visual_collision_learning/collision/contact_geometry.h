#pragma once

// What the geometric recogniser learns at the obstacle (ROS-free): the table plane, the obstacle as the 3-D points
// of its SIFT features, and the contact locus, the body point in 3-D at every posture a push was blocked from
// (vision's verdict), all in the camera frame of learning. Saved to and loaded from models/contact_geometry.yml.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/collision/depth_geometry.h"
#include "visual_collision_learning/vision/feature_set.h"

namespace visual_collision_learning {
namespace collision {

/// A contact geometry file could not be read: what() reads "contact geometry file '<path>': <problem>".
class ContactGeometryFileError : public std::runtime_error {
 public:
  ContactGeometryFileError(const std::string& path, const std::string& problem)
      : std::runtime_error("contact geometry file '" + path + "': " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

constexpr const char* kContactGeometryFormat = "vcl_contact_geometry";
constexpr int kContactGeometryFormatVersion = 1;
constexpr const char* kContactGeometryFileName = "contact_geometry.yml";

/// One feature of the obstacle as learnt: where it was in 3-D and in the image, and its descriptor.
struct ObstacleFeature {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< camera optical frame at learning [m]
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< [px]
  float size = 0.0f;                                ///< keypoint diameter [px]
  std::array<float, vision::kDescriptorSize> descriptor{};
};

/// The learnt geometry; empty() until a learning session with contacts ended.
struct ContactGeometry {
  /// A revision no geometry had before.
  static std::uint64_t nextRevision();

  Plane table;
  std::vector<ObstacleFeature> obstacle;
  std::vector<Eigen::Vector3d> locus;  ///< body points at blocked postures, camera frame at learning [m]
  int learning_frames = 0;             ///< frames the obstacle's features were selected over
  /// Changes whenever the geometry is replaced (learnt or loaded), so that a recogniser re-indexes it; not saved.
  std::uint64_t revision = 0;

  bool empty() const { return obstacle.empty() || locus.empty(); }
  /// Written atomically (a temporary, then renamed), with a checksum line; the folder is made when missing.
  /// @throws std::runtime_error naming path.
  void save(const std::string& path) const;
  /// A new revision. @throws ContactGeometryFileError naming the problem (missing, wrong format or version, a malformed
  ///         line with its number and column, a non-finite value, a count that disagrees, fewer than 3 obstacle
  ///         features or no contact posture, a table normal not of unit length or the camera not above the table,
  ///         a checksum mismatch).
  static ContactGeometry load(const std::string& path);
};

/// Parameters of ContactGeometryLearner (collision.geometric.*, learning side).
struct ContactLearningConfig {
  /// Table: every stride_px-th pixel, plane inliers within table_tolerance_m [m]. stride in [1, 64], tolerance in
  /// (0, 0.1].
  int table_stride_px = 8;
  double table_tolerance_m = 0.01;
  /// An obstacle feature stands at least min_height_m above the table [m], in (0, 1].
  double min_height_m = 0.01;
  /// ... and is static: seen at the same pixel (within static_px [px], (0, 10]) with the same descriptor (within
  /// static_distance, (0, 1e4]) in at least static_fraction ((0, 1]) of the session's frames.
  double static_px = 1.5;
  double static_distance = 200.0;
  double static_fraction = 0.8;
  /// The obstacle is the connected group of such features (neighbours within cluster_link_m [m], (0, 1]) nearest
  /// the contact locus: the static structure the arm was blocked by, not the arm's base or a second object. A group
  /// of fewer than min_features ([3, 1e5]; a pose takes 3 points and RANSAC's min_inliers more) is passed over.
  double cluster_link_m = 0.03;
  int min_features = 4;
  /// A session of fewer frames ([2, 1e6]) or without a contact leaves the geometry learnt before as it was.
  int min_frames = 10;
  /// Depth at a body point: the median within this window radius [px], [0, 10].
  int body_depth_radius_px = 2;

  /// Throws ConfigError naming the first field out of range ("collision.geometric.<field>").
  void validate() const;
};

/// Learns a ContactGeometry over one learning session (the obstacle standing still, the arm pushing into it).
/// The frame of the first blocked posture is the reference (its features in 3-D, the table plane): the obstacle is
/// surely in view there, which it need not be in the session's first frames (a learning switch may reach the
/// learner before the frames of the move that made way for the obstacle). Every later frame says which reference
/// features are still there; every blocked posture adds the body point to the locus. finish() selects the
/// obstacle's features and returns the geometry.
class ContactGeometryLearner {
 public:
  /// @throws ConfigError when config is out of range.
  explicit ContactGeometryLearner(const ContactLearningConfig& config = ContactLearningConfig());

  /// A frame of the session. Returns why it was not used ("" when it was). @throws std::invalid_argument when the
  /// frame is malformed.
  std::string addFrame(const vision::FeatureSet& frame, const DepthImage& depth);
  /// The arm was blocked at body pixel body_px [px] in the frame last given to addFrame(), whose depth this is.
  /// Returns why it was not added ("" when it was, or when it lies within 0.5 mm of a locus point already): no frame
  /// yet, no table in the depth, no valid depth there, the body point on the table, or 5000 points already.
  std::string addContact(const Eigen::Vector2d& body_px, const DepthImage& depth);
  /// The geometry of this session (a new revision), or nullopt (with *why) when it has no contact, too few frames
  /// since the first, or no static feature above the table. The session is then over: the next frame starts a new
  /// one.
  std::optional<ContactGeometry> finish(std::string* why = nullptr);

  /// Frames since the reference (it included).
  std::size_t frames() const { return frames_; }
  std::size_t contacts() const { return locus_.size(); }
  /// Whether any frame came since the last finish().
  bool started() const { return latest_.size() > 0 || frames_ > 0; }

 private:
  ContactLearningConfig config_;
  vision::FeatureSet latest_;  ///< the last frame, until the reference is chosen
  vision::FeatureSet reference_;
  std::vector<std::optional<Eigen::Vector3d>> reference_points_;
  std::vector<int> seen_;  ///< per reference keypoint: later frames that had it
  std::optional<Plane> table_;
  std::vector<Eigen::Vector3d> locus_;
  std::size_t frames_ = 0;
};

}  // namespace collision
}  // namespace visual_collision_learning
