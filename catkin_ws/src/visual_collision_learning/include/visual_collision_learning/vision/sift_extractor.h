#pragma once

#include "visual_collision_learning/vision/feature_set.h"

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

namespace visual_collision_learning {
namespace vision {

/// Parameters of cv::SIFT::create plus an optional region of interest.
struct SiftParams {
  int nfeatures = 0;                 ///< keep the n best keypoints by response; 0 keeps all; >= 0
  int n_octave_layers = 3;           ///< layers per octave (Lowe: 3); in [1, 8]
  double contrast_threshold = 0.04;  ///< DoG contrast threshold (OpenCV divides it by n_octave_layers); in (0, 1)
  double edge_threshold = 10.0;      ///< principal-curvature ratio limit; > 1
  double sigma = 1.6;                ///< Gaussian sigma of octave 0 [pixels]; in (0, 10]
  /// Factor the (ROI) image is resized by before detection; finite, in (0, 1]; 1 = full resolution. OpenCV's
  /// SIFT doubles its input first, so 0.5 costs about a quarter of full resolution and drops the smallest
  /// keypoints (on a fine texture most of them, and the ones that match best). Keypoints are still returned in
  /// full-image coordinates.
  double image_scale = 1.0;
  /// Detect only inside this rectangle [pixels]; an empty rectangle (the default) means the whole image.
  /// It must lie inside the image (checked per frame). Returned coordinates are full-image coordinates.
  cv::Rect roi;

  /// Throws ConfigError naming the first field out of range (the ROI is checked against the image in extract()).
  void validate() const;
};

/// SIFT detection and description of one frame (run once per frame; everything later consumes the
/// FeatureSet). Not thread-safe: use one extractor per thread.
class SiftExtractor {
 public:
  /// @throws ConfigError when params are out of range.
  explicit SiftExtractor(const SiftParams& params = SiftParams());

  /// Detects keypoints and computes descriptors.
  /// @param image 8-bit mono (CV_8UC1), RGB (CV_8UC3, channel order R, G, B as in sensor_msgs rgb8) or
  ///        RGBA (CV_8UC4).
  /// @return keypoints in full-image coordinates [pixels] and an N x 128 CV_32F descriptor matrix
  ///         (0 x 128 when nothing is found). With image_scale s < 1, size is the one found on the resized
  ///         image divided by s, x and y are mapped back as pixel centres by the resize factor actually used
  ///         (s up to rounding), so that they agree with full-resolution positions; `octave` stays the octave
  ///         word of the resized image.
  /// @throws std::invalid_argument when the image is empty, of an unsupported type, or when the ROI does
  ///         not lie inside it; the message says which.
  /// `detect_compute_ms`, if given, receives the time of OpenCV's bare detectAndCompute alone [ms]: the
  /// yardstick that tells what the rest of the pipeline adds to SIFT itself.
  FeatureSet extract(const cv::Mat& image, double* detect_compute_ms = nullptr);

  const SiftParams& params() const { return params_; }

 private:
  SiftParams params_;
  cv::Ptr<cv::SIFT> sift_;
};

}  // namespace vision
}  // namespace visual_collision_learning
