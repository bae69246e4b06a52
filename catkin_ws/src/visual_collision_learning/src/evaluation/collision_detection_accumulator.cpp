#include "visual_collision_learning/evaluation/collision_detection_accumulator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace visual_collision_learning {
namespace evaluation {

CollisionDetectionAccumulator::CollisionDetectionAccumulator(double contact_distance_m)
    : contact_distance_m_(contact_distance_m) {
  if (!(std::isfinite(contact_distance_m) && contact_distance_m >= 0)) {
    throw std::invalid_argument("contact_distance_m must be finite and >= 0");
  }
}

double CollisionDetectionAccumulator::Table::tpr() const {
  return collision_images > 0 ? static_cast<double>(tp) / collision_images : std::numeric_limits<double>::quiet_NaN();
}

double CollisionDetectionAccumulator::Table::fpr() const {
  const int free = tn + fp;
  return free > 0 ? static_cast<double>(fp) / free : std::numeric_limits<double>::quiet_NaN();
}

CollisionDetectionAccumulator::Table CollisionDetectionAccumulator::table(const std::string& recognizer) const {
  Table t;
  const auto v = verdicts_.find(recognizer);
  for (std::uint32_t id : images_) {
    const auto d = distance_.find(id);
    if (d == distance_.end()) {
      ++t.no_truth;
      continue;
    }
    ++t.images;
    const bool truth = d->second <= contact_distance_m_;
    bool said = false;
    if (v == verdicts_.end() || !v->second.count(id)) {
      ++t.missing;
    } else {
      said = v->second.at(id);
    }
    t.collision_images += truth;
    t.tp += truth && said;
    t.fn += truth && !said;
    t.fp += !truth && said;
    t.tn += !truth && !said;
  }
  return t;
}

namespace {

Json tableJson(const CollisionDetectionAccumulator::Table& t) {
  Json j = Json::object();
  j["images"] = t.images;
  j["collision_images"] = t.collision_images;
  j["tp"] = t.tp;
  j["fn"] = t.fn;
  j["fp"] = t.fp;
  j["tn"] = t.tn;
  j["tpr"] = t.tpr();
  j["fpr"] = t.fpr();
  j["missing"] = t.missing;
  j["no_truth"] = t.no_truth;
  return j;
}

}  // namespace

Json CollisionDetectionAccumulator::block(const std::string& default_recognizer) const {
  Json j = tableJson(table(default_recognizer));
  j["recognizer"] = default_recognizer;
  j["contact_distance_m"] = contact_distance_m_;
  Json by = Json::object();
  for (const auto& kv : verdicts_) by[kv.first] = tableJson(table(kv.first));
  if (!verdicts_.count(default_recognizer)) by[default_recognizer] = tableJson(table(default_recognizer));
  j["by_recognizer"] = by;
  return j;
}

}  // namespace evaluation
}  // namespace visual_collision_learning
