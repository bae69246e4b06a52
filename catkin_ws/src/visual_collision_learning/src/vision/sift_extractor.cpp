#include "visual_collision_learning/vision/sift_extractor.h"

#include "visual_collision_learning/vision/config_error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace visual_collision_learning {
namespace vision {

void SiftParams::validate() const {
  if (nfeatures < 0) throw ConfigError("sift.nfeatures", mustBe(">= 0", nfeatures));
  if (n_octave_layers < 1 || n_octave_layers > 8)
    throw ConfigError("sift.n_octave_layers", mustBe("in [1, 8]", n_octave_layers));
  if (!(contrast_threshold > 0.0 && contrast_threshold < 1.0)) {
    throw ConfigError("sift.contrast_threshold", mustBe("in (0, 1)", contrast_threshold));
  }
  if (!(edge_threshold > 1.0 && edge_threshold < 1e6))
    throw ConfigError("sift.edge_threshold", mustBe("in (1, 1e6)", edge_threshold));
  if (!(sigma > 0.0 && sigma <= 10.0)) throw ConfigError("sift.sigma", mustBe("in (0, 10]", sigma));
  if (!(std::isfinite(image_scale) && image_scale > 0.0 && image_scale <= 1.0))
    throw ConfigError("sift.image_scale", mustBe("finite, in (0, 1]", image_scale));
  if (roi.width < 0 || roi.height < 0 || roi.x < 0 || roi.y < 0) {
    std::ostringstream s;
    s << "must have x, y, width, height >= 0, got " << roi;
    throw ConfigError("sift.roi", s.str());
  }
}

SiftExtractor::SiftExtractor(const SiftParams& params) : params_(params) {
  params_.validate();
  sift_ = cv::SIFT::create(params_.nfeatures, params_.n_octave_layers, params_.contrast_threshold,
                           params_.edge_threshold, params_.sigma);
}

FeatureSet SiftExtractor::extract(const cv::Mat& image, double* detect_compute_ms) {
  if (image.empty()) throw std::invalid_argument("SiftExtractor::extract: the input image is empty (0 x 0 pixels)");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    std::ostringstream s;
    s << "SiftExtractor::extract: unsupported image type " << image.type() << " (" << image.channels()
      << " channels, depth " << image.depth() << "); expected CV_8UC1 mono, CV_8UC3 RGB or CV_8UC4 RGBA";
    throw std::invalid_argument(s.str());
  }
  cv::Rect roi(0, 0, image.cols, image.rows);
  if (!params_.roi.empty()) {
    if ((params_.roi & roi) != params_.roi) {
      std::ostringstream s;
      s << "SiftExtractor::extract: sift.roi " << params_.roi << " does not lie inside the " << image.cols << " x "
        << image.rows << " image";
      throw std::invalid_argument(s.str());
    }
    roi = params_.roi;
  }

  cv::Mat gray;
  const cv::Mat view = image(roi);
  if (image.channels() == 3) {
    cv::cvtColor(view, gray, cv::COLOR_RGB2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(view, gray, cv::COLOR_RGBA2GRAY);
  } else {
    gray = view;
  }
  // OpenCV 4.6's SIFT always doubles its input first (octave -1), so on a half-resolution image it costs about a
  // quarter and loses the keypoints of that octave, the smallest; coordinates are mapped back to full resolution.
  // On a fine texture those are most keypoints and the ones that match (the default scene: 3080 -> 1159).
  const double scale = params_.image_scale;
  double to_full_x = 1.0, to_full_y = 1.0;  // the resize factors actually applied (scale up to rounding), inverted
  if (scale < 1.0) {
    const cv::Size size(std::max(1, cvRound(gray.cols * scale)), std::max(1, cvRound(gray.rows * scale)));
    cv::Mat small;
    cv::resize(gray, small, size, 0, 0, cv::INTER_AREA);
    to_full_x = static_cast<double>(gray.cols) / small.cols;
    to_full_y = static_cast<double>(gray.rows) / small.rows;
    gray = small;
  }

  std::vector<cv::KeyPoint> cv_keypoints;
  FeatureSet out;
  const auto start = std::chrono::steady_clock::now();
  sift_->detectAndCompute(gray, cv::noArray(), cv_keypoints, out.descriptors);
  if (detect_compute_ms) {
    *detect_compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  out.keypoints = fromCvKeypoints(cv_keypoints);
  for (Keypoint& k : out.keypoints) {
    if (scale < 1.0) {
      // Not just x / scale: OpenCV 4.6's SIFT reports positions 0.25 px right of and below pixel centres (it halves
      // the coordinates found on its bilinearly doubled image), at either resolution. Undoing that bias, resizing
      // pixel centres ((x + 0.5) * r - 0.5) and applying it again makes half- and full-resolution positions agree
      // (without this, half-resolution keypoints sit (-0.25, -0.25) px off the full-resolution ones on average).
      k.x = static_cast<float>((k.x + 0.25) * to_full_x - 0.25);
      k.y = static_cast<float>((k.y + 0.25) * to_full_y - 0.25);
      k.size = static_cast<float>(k.size / scale);
    }
    k.x += static_cast<float>(roi.x);
    k.y += static_cast<float>(roi.y);
  }
  if (out.descriptors.empty()) out.descriptors.create(0, kDescriptorSize, CV_32F);
  return out;
}

}  // namespace vision
}  // namespace visual_collision_learning
