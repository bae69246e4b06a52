#pragma once

#include "visual_collision_learning/vision/body_model.h"
#include "visual_collision_learning/vision/feature_set.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// How a BodyModelLearner builds a model from body observations.
struct BodyModelLearnerConfig {
  int min_frames = 10;             ///< fewer training frames (or fewer aligned to one part): no model; in [2, 100000]
  int min_alignment_inliers = 6;   ///< a training frame joins the part when this many of its features agree; in [2, 1000]
  int min_support = 2;             ///< features seen on the part in fewer training frames are dropped; in [1, 1000]
  int max_entries = 2000;          ///< the best-supported features kept; in [4, 100000]
  BodyLocalizationParams localization;  ///< the fit that aligns training frames (and the model's default)

  /// Throws ConfigError naming the first field out of range ("learner.<field>" or "localization.<field>").
  void validate() const;
};

/// The model could not be built: what() says why (too few observations, no shared part).
class BodyModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What build() did, for the log and the note.
struct BodyModelReport {
  int frames = 0;        ///< training frames offered
  int usable = 0;        ///< of those, with enough features to align
  int aligned = 0;       ///< joined to the modelled part
  int seed = -1;         ///< the frame the part frame was taken from (index among those offered)
  int entries = 0;       ///< model features after pruning
  double typical_inliers = 0;
};

/// Learns a BodyModel from what body acquisition saw: the members of the selected cluster (paper Eq. 2) of
/// each body observation, i.e. features on whatever part of the arm moved most that time. The part chosen is the
/// one most observations share: the training frame whose features align (fitPart) with the most others is the
/// seed; then every frame that aligns with the growing model adds its features, mapped into the seed's frame, and
/// raises the support of those it shares. Features seen only once are dropped (unstable or mismatched), and the
/// reference point is the support-weighted centroid of the rest: a fixed material point of that part.
class BodyModelLearner {
 public:
  /// @throws ConfigError when `config` is out of range.
  explicit BodyModelLearner(const BodyModelLearnerConfig& config = BodyModelLearnerConfig());

  /// Keeps the features frame[members[k]] (copied). @throws std::invalid_argument, adding nothing, when the set is
  /// malformed or an index is out of range.
  void add(const FeatureSet& frame, const std::vector<int>& members);
  std::size_t frames() const { return frames_.size(); }
  void clear() { frames_.clear(); }

  /// @throws BodyModelError saying why when no model can be built.
  BodyModel build(BodyModelReport* report = nullptr) const;

  const BodyModelLearnerConfig& config() const { return config_; }

 private:
  BodyModelLearnerConfig config_;
  std::vector<FeatureSet> frames_;
};

}  // namespace vision
}  // namespace visual_collision_learning
