#include "visual_collision_learning/collision/memory_index.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <sstream>
#include <stdexcept>

namespace visual_collision_learning {
namespace collision {

namespace {

constexpr int kWidth = vision::kDescriptorSize;

/// Relative and absolute slack of the pruning bound, far above the float rounding of the projections (about
/// 1e-4 relative at the distances that matter), so that rounding never rules out a true neighbour.
constexpr float kBoundScale = 1.002f;
constexpr float kBoundSlack = 64.0f;

/// Sum of squared differences of 8 floats (OpenCV's portable SIMD: SSE, NEON, ...; a plain tree sum otherwise).
inline float squaredDistance8(const float* a, const float* b) {
#if CV_SIMD128
  const cv::v_float32x4 d0 = cv::v_load(a) - cv::v_load(b);
  const cv::v_float32x4 d1 = cv::v_load(a + 4) - cv::v_load(b + 4);
  return cv::v_reduce_sum(d0 * d0 + d1 * d1);
#else
  float d[8];
  for (int k = 0; k < 8; ++k) d[k] = (a[k] - b[k]) * (a[k] - b[k]);
  return ((d[0] + d[1]) + (d[2] + d[3])) + ((d[4] + d[5]) + (d[6] + d[7]));
#endif
}

void checkMatchParams(const char* caller, double match_distance, double ratio) {
  if (!(match_distance > 0.0 && std::isfinite(match_distance))) {
    throw std::invalid_argument(std::string(caller) + ": match_distance must be finite and > 0");
  }
  if (!(ratio > 0.0 && ratio <= 1.0)) throw std::invalid_argument(std::string(caller) + ": ratio must be in (0, 1]");
}

}  // namespace

MemoryIndex::MemoryIndex(const CollisionFeatureMemory& memory)
    : built_(true), revision_(memory.revision()), count_(memory.size()) {
  data_.resize(count_ * kWidth);
  for (std::size_t j = 0; j < count_; ++j) {
    std::copy(memory.entries()[j].descriptor.begin(), memory.entries()[j].descriptor.end(), data_.begin() + j * kWidth);
  }
  pruned_ = count_ >= kMinPruned;
  if (!pruned_) return;
  const cv::Mat rows(static_cast<int>(count_), kWidth, CV_32F, data_.data());
  const cv::PCA pca(rows, cv::noArray(), cv::PCA::DATA_AS_ROW, kAxes);
  cv::Mat mean, axes;
  pca.mean.convertTo(mean, CV_32F);
  pca.eigenvectors.convertTo(axes, CV_64F);
  mean_.assign(mean.ptr<float>(), mean.ptr<float>() + kWidth);
  // The bound needs orthonormal axes, which PCA gives only up to rounding, and not for a rank-deficient memory
  // (its extra eigenvectors may be anything): Gram-Schmidt in double, a degenerate axis left at 0 (it then adds
  // nothing to the bound, which stays a lower bound).
  axes_.assign(static_cast<std::size_t>(kAxes) * kWidth, 0.0f);
  std::vector<std::vector<double>> kept;
  for (int k = 0; k < std::min(kAxes, axes.rows); ++k) {
    std::vector<double> v(axes.ptr<double>(k), axes.ptr<double>(k) + kWidth);
    bool finite = true;
    for (double x : v) finite = finite && std::isfinite(x);
    if (!finite) continue;
    for (const std::vector<double>& u : kept) {
      double dot = 0.0;
      for (int c = 0; c < kWidth; ++c) dot += u[c] * v[c];
      for (int c = 0; c < kWidth; ++c) v[c] -= dot * u[c];
    }
    double norm = 0.0;
    for (double x : v) norm += x * x;
    norm = std::sqrt(norm);
    if (!(norm > 1e-6)) continue;
    for (double& x : v) x /= norm;
    for (int c = 0; c < kWidth; ++c) {
      axes_[static_cast<std::size_t>(k) * kWidth + static_cast<std::size_t>(c)] = static_cast<float>(v[c]);
    }
    kept.push_back(std::move(v));
  }
  projected_.resize(count_ * kAxes);
  std::vector<float> centred(kWidth);
  for (std::size_t j = 0; j < count_; ++j) {
    const float* d = data_.data() + j * kWidth;
    for (int c = 0; c < kWidth; ++c) centred[c] = d[c] - mean_[c];
    for (int k = 0; k < kAxes; ++k) {
      const float* u = axes_.data() + static_cast<std::size_t>(k) * kWidth;
      float s = 0.0f;
      for (int c = 0; c < kWidth; ++c) s += u[c] * centred[c];
      projected_[j * kAxes + k] = s;
    }
  }
  stride_ = (count_ + 7) / 8 * 8;
  by_axis_.assign(static_cast<std::size_t>(kFirstStage) * stride_, 0.0f);
  for (int k = 0; k < kFirstStage; ++k) {
    for (std::size_t j = 0; j < count_; ++j)
      by_axis_[static_cast<std::size_t>(k) * stride_ + j] = projected_[j * kAxes + k];
  }
}

MemoryNeighbours MemoryIndex::nearestTwo(const float* descriptor, double radius) const {
  Scratch scratch;
  return search(descriptor, radius, scratch);
}

MemoryNeighbours MemoryIndex::search(const float* descriptor, double radius, Scratch& scratch) const {
  MemoryNeighbours nb;
  const float r2 = static_cast<float>(radius * radius);
  float d1 = r2, d2 = r2;  // squared; entries at >= radius are not reported
  float limit = d2 * kBoundScale + kBoundSlack;
  // The entries to compute the full distance of, in ascending order.
  auto consider = [&](std::size_t j) {
    const float d = cv::hal::normL2Sqr_(descriptor, data_.data() + j * kWidth, kWidth);
    if (d >= d2) return;
    if (d < d1) {
      d2 = d1;
      nb.second = nb.first;
      d1 = d;
      nb.first = static_cast<int>(j);
    } else {
      d2 = d;
      nb.second = static_cast<int>(j);
    }
    limit = d2 * kBoundScale + kBoundSlack;
  };
  if (!pruned_) {
    for (std::size_t j = 0; j < count_; ++j) consider(j);
  } else {
    // p = U (descriptor - mean), each dot product as 8 interleaved sums (vectorisable).
    float centred[kWidth];
    for (int c = 0; c < kWidth; ++c) centred[c] = descriptor[c] - mean_[c];
    alignas(16) float p[kAxes];
    for (int k = 0; k < kAxes; ++k) {
      const float* u = axes_.data() + static_cast<std::size_t>(k) * kWidth;
      float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      for (int c = 0; c < kWidth; c += 8) {
        for (int t = 0; t < 8; ++t) acc[t] += u[c + t] * centred[c + t];
      }
      p[k] = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
    }
    // Stage 1, over every entry: the bound on the first kFirstStage axes, axis by axis over contiguous arrays
    // (vectorised), then the survivors listed without a branch.
    std::vector<float>& bound = scratch.bound;
    std::vector<std::uint32_t>& survivors = scratch.survivors;
    bound.resize(stride_);
    survivors.resize(stride_);
    // Blocks of 8 entries, the sums kept in registers across the axes.
    for (std::size_t j = 0; j < stride_; j += 8) {
#if CV_SIMD128
      cv::v_float32x4 acc0 = cv::v_setzero_f32(), acc1 = cv::v_setzero_f32();
      for (int k = 0; k < kFirstStage; ++k) {
        const float* column = by_axis_.data() + static_cast<std::size_t>(k) * stride_ + j;
        const cv::v_float32x4 pk = cv::v_setall_f32(p[k]);
        const cv::v_float32x4 e0 = pk - cv::v_load(column), e1 = pk - cv::v_load(column + 4);
        acc0 = cv::v_fma(e0, e0, acc0);
        acc1 = cv::v_fma(e1, e1, acc1);
      }
      cv::v_store(bound.data() + j, acc0);
      cv::v_store(bound.data() + j + 4, acc1);
#else
      float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      for (int k = 0; k < kFirstStage; ++k) {
        const float* column = by_axis_.data() + static_cast<std::size_t>(k) * stride_ + j;
        for (int t = 0; t < 8; ++t) acc[t] += (p[k] - column[t]) * (p[k] - column[t]);
      }
      std::copy(acc, acc + 8, bound.data() + j);
#endif
    }
    std::size_t n = 0;
    for (std::size_t j = 0; j < count_; ++j) {  // the padding beyond count_ is never listed
      survivors[n] = static_cast<std::uint32_t>(j);
      n += bound[j] <= limit ? 1 : 0;
    }
    // Stages 2 and 3, for the survivors only (about 3 % and 0.1 % of the entries remain for SIFT): the bound over
    // the next 8 axes, then over all kAxes.
    for (std::size_t s = 0; s < n; ++s) {
      const std::size_t j = survivors[s];
      const float* pj = projected_.data() + j * kAxes;
      float lb = bound[j] + squaredDistance8(p + kFirstStage, pj + kFirstStage);
      if (lb > limit) continue;
      for (int k = kFirstStage + 8; k < kAxes; k += 8) lb += squaredDistance8(p + k, pj + k);
      if (lb > limit) continue;
      consider(j);
    }
  }
  if (nb.first >= 0) nb.d1 = std::sqrt(d1);
  if (nb.second >= 0) nb.d2 = std::sqrt(d2);
  return nb;
}

std::vector<MemoryMatch> MemoryIndex::match(const vision::FeatureSet& frame, double match_distance,
                                            double ratio) const {
  std::vector<int> all(frame.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return match(frame, all, match_distance, ratio);
}

std::vector<MemoryMatch> MemoryIndex::match(const vision::FeatureSet& frame, const std::vector<int>& indices,
                                            double match_distance, double ratio) const {
  checkMatchParams("MemoryIndex::match", match_distance, ratio);
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument("MemoryIndex::match: " + bad);
  for (int i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= frame.size()) {
      std::ostringstream s;
      s << "MemoryIndex::match: index " << i << " is outside the frame's " << frame.size() << " keypoints";
      throw std::invalid_argument(s.str());
    }
  }
  std::vector<MemoryMatch> matches;
  if (count_ == 0) return matches;
  const double radius = match_distance / ratio;
  Scratch scratch;
  for (int i : indices) {
    const MemoryNeighbours nb = search(frame.descriptors.ptr<float>(i), radius, scratch);
    if (nb.first < 0 || !(nb.d1 < match_distance)) continue;
    if (nb.second >= 0 && !(nb.d1 < ratio * nb.d2)) continue;
    matches.push_back(MemoryMatch{i, nb.first, nb.d1, nb.d2});
  }
  return matches;
}

}  // namespace collision
}  // namespace visual_collision_learning
