#include "visual_collision_learning/vision/body_model_learner.h"

#include "visual_collision_learning/vision/config_error.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace visual_collision_learning {
namespace vision {
namespace {

std::vector<BodyModelEntry> entriesOf(const FeatureSet& frame) {
  std::vector<BodyModelEntry> entries(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const Keypoint& k = frame.keypoints[i];
    entries[i].position = {k.x, k.y};
    entries[i].angle_deg = k.angle;
    entries[i].size = k.size;
    const float* d = frame.descriptors.ptr<float>(static_cast<int>(i));
    std::copy(d, d + kDescriptorSize, entries[i].descriptor.begin());
  }
  return entries;
}

cv::Point2d centroid(const std::vector<BodyModelEntry>& entries, bool weighted) {
  cv::Point2d sum(0, 0);
  double w = 0;
  for (const BodyModelEntry& e : entries) {
    const double k = weighted ? e.support : 1.0;
    sum += k * e.position;
    w += k;
  }
  return w > 0 ? sum / w : sum;
}

/// The growing part: entries in the seed's frame.
struct Part {
  std::vector<BodyModelEntry> entries;
  cv::Mat descriptors;

  PartFit fit(const FeatureSet& frame, const BodyLocalizationParams& params) const {
    return fitPart(entries, descriptors, centroid(entries, false), frame, params);
  }

  /// Maps the frame into the part frame: the features that agreed raise their entry's support and refine its
  /// place (running mean); the others become new entries.
  void merge(const FeatureSet& frame, const PartFit& fit) {
    const Similarity2d back = fit.transform.inverse();
    std::vector<bool> agreed(frame.size(), false);
    for (const auto& [m, f] : fit.inliers) {
      BodyModelEntry& e = entries[static_cast<std::size_t>(m)];
      const Keypoint& k = frame.keypoints[static_cast<std::size_t>(f)];
      e.position = (e.position * e.support + back.apply({k.x, k.y})) / (e.support + 1.0);
      ++e.support;
      agreed[static_cast<std::size_t>(f)] = true;
    }
    const double theta_deg = fit.transform.theta * 180.0 / M_PI;
    for (std::size_t f = 0; f < frame.size(); ++f) {
      if (agreed[f]) continue;
      const Keypoint& k = frame.keypoints[f];
      BodyModelEntry e;
      e.position = back.apply({k.x, k.y});
      e.angle_deg = std::fmod(k.angle - theta_deg + 720.0, 360.0);
      e.size = k.size / fit.transform.scale;
      const float* d = frame.descriptors.ptr<float>(static_cast<int>(f));
      std::copy(d, d + kDescriptorSize, e.descriptor.begin());
      entries.push_back(e);
    }
    descriptors = descriptorMatrix(entries);
  }
};

}  // namespace

void BodyModelLearnerConfig::validate() const {
  const std::string p = "learner.";
  if (!(min_frames >= 2 && min_frames <= 100000)) throw ConfigError(p + "min_frames", mustBe("in [2, 100000]", min_frames));
  if (!(min_alignment_inliers >= 2 && min_alignment_inliers <= 1000)) {
    throw ConfigError(p + "min_alignment_inliers", mustBe("in [2, 1000]", min_alignment_inliers));
  }
  if (!(min_support >= 1 && min_support <= 1000)) throw ConfigError(p + "min_support", mustBe("in [1, 1000]", min_support));
  if (!(max_entries >= 4 && max_entries <= 100000)) throw ConfigError(p + "max_entries", mustBe("in [4, 100000]", max_entries));
  localization.validate();
}

BodyModelLearner::BodyModelLearner(const BodyModelLearnerConfig& config) : config_(config) { config_.validate(); }

void BodyModelLearner::add(const FeatureSet& frame, const std::vector<int>& members) {
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument("BodyModelLearner::add: malformed frame: " + bad);
  FeatureSet kept;
  kept.descriptors = cv::Mat(static_cast<int>(members.size()), kDescriptorSize, CV_32F);
  for (std::size_t k = 0; k < members.size(); ++k) {
    const int i = members[k];
    if (i < 0 || static_cast<std::size_t>(i) >= frame.size()) {
      throw std::invalid_argument("BodyModelLearner::add: member index " + std::to_string(i) + " out of range (" +
                                  std::to_string(frame.size()) + " keypoints)");
    }
    kept.keypoints.push_back(frame.keypoints[static_cast<std::size_t>(i)]);
    frame.descriptors.row(i).copyTo(kept.descriptors.row(static_cast<int>(k)));
  }
  frames_.push_back(std::move(kept));
}

BodyModel BodyModelLearner::build(BodyModelReport* report) const {
  BodyModelReport r;
  r.frames = static_cast<int>(frames_.size());
  const BodyLocalizationParams& params = config_.localization;
  std::vector<int> usable;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (static_cast<int>(frames_[i].size()) >= config_.min_alignment_inliers) usable.push_back(static_cast<int>(i));
  }
  r.usable = static_cast<int>(usable.size());
  if (report) *report = r;
  if (r.usable < config_.min_frames) {
    throw BodyModelError("body model: " + std::to_string(r.usable) + " of " + std::to_string(r.frames) +
                         " body observations have " + std::to_string(config_.min_alignment_inliers) +
                         " or more features, need " + std::to_string(config_.min_frames));
  }
  // The seed: the frame whose features agree with the most others, summed over the frames it aligns with.
  std::vector<long> score(usable.size(), 0);
  for (std::size_t a = 0; a < usable.size(); ++a) {
    Part part;
    part.entries = entriesOf(frames_[static_cast<std::size_t>(usable[a])]);
    part.descriptors = descriptorMatrix(part.entries);
    for (std::size_t b = 0; b < usable.size(); ++b) {
      if (a == b) continue;
      const PartFit fit = part.fit(frames_[static_cast<std::size_t>(usable[b])], params);
      const auto n = static_cast<long>(fit.inliers.size());
      if (fit.found && n >= config_.min_alignment_inliers) score[a] += n;
    }
  }
  const std::size_t seed = static_cast<std::size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  r.seed = usable[seed];

  Part part;
  part.entries = entriesOf(frames_[static_cast<std::size_t>(r.seed)]);
  part.descriptors = descriptorMatrix(part.entries);
  std::vector<bool> aligned(usable.size(), false);
  aligned[seed] = true;
  // Rounds: a frame that shares too little with the part now may share enough once others have joined.
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t b = 0; b < usable.size(); ++b) {
      if (aligned[b]) continue;
      const FeatureSet& frame = frames_[static_cast<std::size_t>(usable[b])];
      const PartFit fit = part.fit(frame, params);
      if (!fit.found || static_cast<int>(fit.inliers.size()) < config_.min_alignment_inliers) continue;
      part.merge(frame, fit);
      aligned[b] = true;
      grew = true;
    }
  }
  r.aligned = static_cast<int>(std::count(aligned.begin(), aligned.end(), true));
  if (report) *report = r;
  if (r.aligned < config_.min_frames) {
    throw BodyModelError("body model: only " + std::to_string(r.aligned) + " of " + std::to_string(r.usable) +
                         " body observations show one rigid part of the arm, need " + std::to_string(config_.min_frames));
  }
  std::vector<BodyModelEntry> kept;
  for (const BodyModelEntry& e : part.entries) {
    if (e.support >= config_.min_support) kept.push_back(e);
  }
  std::stable_sort(kept.begin(), kept.end(), [](const BodyModelEntry& a, const BodyModelEntry& b) { return a.support > b.support; });
  if (kept.size() > static_cast<std::size_t>(config_.max_entries)) kept.resize(static_cast<std::size_t>(config_.max_entries));
  if (static_cast<int>(kept.size()) < params.min_votes) {
    throw BodyModelError("body model: only " + std::to_string(kept.size()) + " features were seen in " +
                         std::to_string(config_.min_support) + " or more training frames, need " +
                         std::to_string(params.min_votes));
  }
  const cv::Point2d reference = centroid(kept, true);
  // The typical support of a fit: the median over the aligned training frames, for the confidence.
  BodyModel model(kept, reference, 1.0, params);
  std::vector<int> inliers;
  for (std::size_t b = 0; b < usable.size(); ++b) {
    if (!aligned[b]) continue;
    const BodyLocalization l = model.localize(frames_[static_cast<std::size_t>(usable[b])]);
    if (l.found) inliers.push_back(l.inliers);
  }
  double typical = 1.0;
  if (!inliers.empty()) {
    std::nth_element(inliers.begin(), inliers.begin() + static_cast<long>(inliers.size() / 2), inliers.end());
    typical = std::max(1, inliers[inliers.size() / 2]);
  }
  r.entries = static_cast<int>(kept.size());
  r.typical_inliers = typical;
  if (report) *report = r;
  return BodyModel(std::move(kept), reference, typical, params);
}

}  // namespace vision
}  // namespace visual_collision_learning
