#pragma once

#include "visual_collision_learning/common/json.h"

#include <cstdint>
#include <map>
#include <set>
#include <string>

namespace visual_collision_learning {
namespace evaluation {

/// Table 1 of the paper for one test set: whether each image holds collision-relevant features, as each
/// recogniser said, against the ground truth "the arm is within contact_distance_m of an obstacle".
/// Blocks `collision_detection` (place A) and `collision_detection_moved` (place B) of metrics.json.
///
/// Inputs are plain: the test images (command ids, from the driver's probe set), the least arm-obstacle
/// distance of each (ground_truth/state), and each recogniser's verdict (collision_state), in any order.
/// An image whose verdict never came counts as "recognised as no collision" for every recogniser and is
/// counted in `missing`; an image without ground truth is not scored and counted in `no_truth`.
class CollisionDetectionAccumulator {
 public:
  /// @throws std::invalid_argument unless contact_distance_m is finite and >= 0.
  explicit CollisionDetectionAccumulator(double contact_distance_m);

  void addImage(std::uint32_t id) { images_.insert(id); }
  /// The least distance [m] between the arm and any obstacle in the image (< 0: penetrating).
  void addTruth(std::uint32_t id, double distance_m) { distance_[id] = distance_m; }
  void addVerdict(const std::string& recognizer, std::uint32_t id, bool collision) { verdicts_[recognizer][id] = collision; }

  bool hasData() const { return !images_.empty(); }

  struct Table {
    int images = 0, collision_images = 0, tp = 0, fn = 0, fp = 0, tn = 0, missing = 0, no_truth = 0;
    double tpr() const;  ///< tp / collision_images, NaN with none
    double fpr() const;  ///< fp / (images - collision_images), NaN with none
  };
  Table table(const std::string& recognizer) const;

  /// {images, collision_images, tp, fn, fp, tn, tpr, fpr, missing, no_truth} of `default_recognizer`, then
  /// `recognizer` (its name), `contact_distance_m`, and `by_recognizer` (the same per recogniser, by name).
  Json block(const std::string& default_recognizer) const;

 private:
  double contact_distance_m_;
  std::set<std::uint32_t> images_;
  std::map<std::uint32_t, double> distance_;
  std::map<std::string, std::map<std::uint32_t, bool>> verdicts_;
};

}  // namespace evaluation
}  // namespace visual_collision_learning
