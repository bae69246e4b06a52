#include "visual_collision_learning/evaluation/body_tracking_accumulator.h"

#include "visual_collision_learning/evaluation/error_statistics.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace visual_collision_learning {
namespace evaluation {

void BodyTrackingAccumulator::addPoint(const MaterialPoint& point) {
  if (point.link != 1 && point.link != 2) throw std::invalid_argument("BodyTrackingAccumulator: link must be 1 or 2");
  points_.push_back(point);
  ++on_link_[point.link - 1];
}

BodyTrackingSummary BodyTrackingAccumulator::summary() const {
  BodyTrackingSummary s;
  s.observations = observations_;
  s.found = found_;
  const int modal = on_link_[1] > on_link_[0] ? 2 : 1;
  const int n = on_link_[modal - 1];
  s.modal_link_rate = rate(n, found_);
  if (n == 0) return s;
  s.modal_link = modal;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const MaterialPoint& p : points_) {
    if (p.link == modal) mean += p.in_link;
  }
  mean /= static_cast<double>(n);
  double squares = 0;
  for (const MaterialPoint& p : points_) {
    if (p.link == modal) squares += (p.in_link - mean).squaredNorm();
  }
  s.mean_point_in_link_m = mean;
  s.spread_mm = 1000.0 * std::sqrt(squares / static_cast<double>(n));
  return s;
}

std::optional<MaterialPoint> BodyTrackingAccumulator::meanPoint() const {
  const BodyTrackingSummary s = summary();
  if (s.modal_link == 0) return std::nullopt;
  return MaterialPoint{s.modal_link, s.mean_point_in_link_m};
}

std::vector<MaterialPoint> BodyTrackingAccumulator::listedPoints() const {
  const std::size_t n = points_.size();
  if (n <= kMaxListedPoints) return points_;
  std::vector<MaterialPoint> listed;
  listed.reserve(kMaxListedPoints);
  // floor(k n / 1000) grows by at least 1 per k when n > 1000: no point twice. In 64 bits: k n stays far from overflow.
  for (std::size_t k = 0; k < kMaxListedPoints; ++k) listed.push_back(points_[k * n / kMaxListedPoints]);
  return listed;
}

namespace {

/// [m] -> [mm], rounded to 0.1 mm (half away from zero).
double tenthMm(double metres) { return std::round(metres * 1e4) / 10.0; }

}  // namespace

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
  Json points = Json::array();
  for (const MaterialPoint& p : listedPoints()) {
    Json row = Json::array();
    row.push_back(p.link);
    row.push_back(tenthMm(p.in_link.x()));
    row.push_back(tenthMm(p.in_link.y()));
    points.push_back(std::move(row));
  }
  b["points_mm"] = std::move(points);
  return b;
}

}  // namespace evaluation
}  // namespace visual_collision_learning
