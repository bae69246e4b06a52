#include "visual_collision_learning/evaluation/body_tracking_accumulator.h"

#include "visual_collision_learning/evaluation/error_statistics.h"

#include <cmath>
#include <stdexcept>

namespace visual_collision_learning {
namespace evaluation {

void BodyTrackingAccumulator::addPoint(const MaterialPoint& point) {
  if (point.link != 1 && point.link != 2) throw std::invalid_argument("BodyTrackingAccumulator: link must be 1 or 2");
  points_[point.link - 1].push_back(point.in_link);
}

BodyTrackingSummary BodyTrackingAccumulator::summary() const {
  BodyTrackingSummary s;
  s.observations = observations_;
  s.found = found_;
  const int modal = points_[1].size() > points_[0].size() ? 2 : 1;
  const std::vector<Eigen::Vector3d>& on = points_[modal - 1];
  s.modal_link_rate = rate(static_cast<int>(on.size()), found_);
  if (on.empty()) return s;
  s.modal_link = modal;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : on) mean += p;
  mean /= static_cast<double>(on.size());
  double squares = 0;
  for (const Eigen::Vector3d& p : on) squares += (p - mean).squaredNorm();
  s.mean_point_in_link_m = mean;
  s.spread_mm = 1000.0 * std::sqrt(squares / static_cast<double>(on.size()));
  return s;
}

std::optional<MaterialPoint> BodyTrackingAccumulator::meanPoint() const {
  const BodyTrackingSummary s = summary();
  if (s.modal_link == 0) return std::nullopt;
  return MaterialPoint{s.modal_link, s.mean_point_in_link_m};
}

Json BodyTrackingAccumulator::block() const {
  const BodyTrackingSummary s = summary();
  Json b = Json::object();
  b["observations"] = s.observations;
  b["found"] = s.found;
  b["modal_link"] = s.modal_link > 0 ? Json(s.modal_link) : Json();
  b["modal_link_rate"] = s.modal_link_rate;
  b["spread_mm"] = s.spread_mm;
  Json mean = Json();
  if (s.modal_link > 0) {
    mean = Json::array();
    for (int k = 0; k < 3; ++k) mean.push_back(s.mean_point_in_link_m[k]);
  }
  b["mean_point_in_link_m"] = mean;
  return b;
}

}  // namespace evaluation
}  // namespace visual_collision_learning
