#pragma once

#include "visual_collision_learning/vision/feature_set.h"

#include <opencv2/core.hpp>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// A body model file could not be read: what() names the file and what is wrong with it.
class BodyModelFileError : public std::runtime_error {
 public:
  BodyModelFileError(const std::string& path, const std::string& problem)
      : std::runtime_error("body model '" + path + "': " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// How a BodyModel finds its part in a frame.
struct BodyLocalizationParams {
  double ratio = 0.8;                     ///< Lowe's ratio for model-to-frame descriptor matches, in (0, 1]
  double max_descriptor_distance = 300.0; ///< matches farther than this are no votes (SIFT units), > 0
  /// A vote is where one match puts the reference point (its keypoint plus the entry's offset turned by the
  /// keypoint's orientation); votes within this of each other agree [px], > 0. SIFT orientations are only
  /// good to ~10 degrees, so a vote from an entry 60 px from the reference lands ~10 px off.
  double vote_radius_px = 15.0;
  double vote_angle_deg = 30.0;           ///< agreeing votes also agree on the part's rotation within this, in (0, 180]
  double inlier_px = 3.0;                 ///< after the fit, a match within this of where the fit puts its entry agrees [px], > 0
  int min_votes = 4;                      ///< fewer agreeing matches: not found; in [2, 1000]
  double max_scale_change = 1.3;          ///< a fit that scales the part by more than this (or less than its inverse) is refused, >= 1

  /// Throws ConfigError naming the first field out of range ("localization.<field>").
  void validate() const;
};

/// One feature of the modelled part, in the part's frame (the image coordinates of the training frame the model
/// was built around).
struct BodyModelEntry {
  cv::Point2d position;   ///< [px], part frame
  double angle_deg = 0;   ///< the keypoint's SIFT orientation in the part frame [deg]
  double size = 0;        ///< keypoint diameter [px]
  int support = 1;        ///< training frames in which this feature was seen on the part
  std::array<float, kDescriptorSize> descriptor{};
};

/// Where the model's part is in one frame.
struct BodyLocalization {
  bool found = false;
  std::string reason;             ///< why not, when not found
  cv::Point2d position;           ///< the reference point in the frame [px]
  double rotation_rad = 0;        ///< of the part, from the part frame (image coordinates, y down)
  double scale = 1;               ///< of the part, from the part frame
  int votes = 0;                  ///< descriptor matches that voted
  int inliers = 0;                ///< matches that agree with the fit
  std::vector<int> inlier_indices;  ///< frame keypoints of the agreeing matches, ascending
  double confidence = 0;          ///< inliers / the model's typical inliers, clipped to [0, 1]
};

/// A model of one rigid part of the arm (beyond the paper, §4.5 failure 1: its body cluster wandered over the
/// arm): features with their place on the part and a reference point. Found in a single frame by voting —
/// every descriptor match puts the reference point where its keypoint's position and orientation say —
/// then a least-squares similarity fit on the votes that agree, so that lost, occluded or mismatched features
/// only remove votes. The reference point is a fixed material point: the same part of the arm in every frame.
class BodyModel {
 public:
  BodyModel() = default;
  /// @throws std::invalid_argument when entries are empty, a value is non-finite or typical_inliers < 1.
  BodyModel(std::vector<BodyModelEntry> entries, const cv::Point2d& reference, double typical_inliers,
            const BodyLocalizationParams& params = BodyLocalizationParams());

  bool empty() const { return entries_.empty(); }
  std::size_t size() const { return entries_.size(); }
  const std::vector<BodyModelEntry>& entries() const { return entries_; }
  const cv::Point2d& reference() const { return reference_; }
  double typicalInliers() const { return typical_inliers_; }
  const BodyLocalizationParams& params() const { return params_; }
  /// Applies new localization parameters (the file keeps the model, the config keeps how it is used).
  void setParams(const BodyLocalizationParams& params);
  /// The size of the images the model was learnt on (its positions are their pixels); 0 x 0 when not known.
  const cv::Size& imageSize() const { return image_size_; }
  /// @throws std::invalid_argument for a negative or huge (> 100000 px) side, or only one side 0.
  void setImageSize(const cv::Size& size);
  /// Why the model cannot find its part in frames of `frame` size ("for another camera: learnt on WxH images,
  /// these are wxh"), or "" when the sizes agree or either is not known (0 x 0).
  std::string imageSizeMismatch(const cv::Size& frame) const;

  /// Never throws for bad data: an empty model, a malformed or empty frame, or too few agreeing votes give
  /// found = false with a reason. Const and thread-safe.
  BodyLocalization localize(const FeatureSet& frame) const;

  /// Text file (format vcl_body_model, version 2: with the image size) ending in a checksum line, written atomically.
  /// @throws std::runtime_error naming `path` when it cannot be written.
  void save(const std::string& path) const;
  /// @throws BodyModelFileError when the file is missing, truncated, of another format or version, corrupt, or
  /// holds values out of range. The file is never written to.
  static BodyModel load(const std::string& path, const BodyLocalizationParams& params = BodyLocalizationParams());

 private:
  std::vector<BodyModelEntry> entries_;
  cv::Mat descriptors_;  ///< size() x kDescriptorSize CV_32F, row i = entries_[i].descriptor
  cv::Point2d reference_;
  double typical_inliers_ = 1;
  BodyLocalizationParams params_;
  cv::Size image_size_{0, 0};
};

/// The entries' descriptors as a size() x kDescriptorSize CV_32F matrix, row i = entries[i].descriptor.
cv::Mat descriptorMatrix(const std::vector<BodyModelEntry>& entries);

/// A 2-D similarity x' = s R(theta) x + t, image coordinates.
struct Similarity2d {
  double scale = 1, theta = 0;  ///< [1], [rad]
  cv::Point2d t;
  cv::Point2d apply(const cv::Point2d& p) const;
  Similarity2d inverse() const;
};

/// Least-squares similarity taking from[i] to to[i] (Umeyama 2-D, no reflection); at least two distinct points.
/// @return false when the points are degenerate.
bool fitSimilarity(const std::vector<cv::Point2d>& from, const std::vector<cv::Point2d>& to, Similarity2d& out);

/// The rigid-part fit of `localize` for any two keypoint sets: `model` (positions, orientations, descriptors of a
/// part) voted into `frame`. The learner aligns training frames with it. Never throws for bad data.
struct PartFit {
  bool found = false;
  std::string reason;
  Similarity2d transform;            ///< part frame -> frame
  int votes = 0;
  std::vector<std::pair<int, int>> inliers;  ///< (model index, frame index), by model index
};
PartFit fitPart(const std::vector<BodyModelEntry>& model, const cv::Mat& model_descriptors, const cv::Point2d& reference,
                const FeatureSet& frame, const BodyLocalizationParams& params);

}  // namespace vision
}  // namespace visual_collision_learning
