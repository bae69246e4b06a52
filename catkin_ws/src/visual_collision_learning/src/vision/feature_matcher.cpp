#include "visual_collision_learning/vision/feature_matcher.h"

#include "visual_collision_learning/vision/config_error.h"

#include <opencv2/core/hal/hal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace visual_collision_learning {
namespace vision {

namespace {

/// Points bucketed into square cells (compressed rows: the indices of cell c are
/// items[start[c] .. start[c + 1])), indices ascending within a cell.
class PointGrid {
 public:
  /// `cell` > 0 [pixels]; it is enlarged when the points spread so far that the grid would exceed ~4n cells.
  PointGrid(const std::vector<cv::Point2f>& points, double cell) {
    if (points.empty()) return;
    min_x_ = max_x_ = points[0].x;
    min_y_ = max_y_ = points[0].y;
    for (const cv::Point2f& p : points) {
      min_x_ = std::min(min_x_, p.x);
      max_x_ = std::max(max_x_, p.x);
      min_y_ = std::min(min_y_, p.y);
      max_y_ = std::max(max_y_, p.y);
    }
    const double max_cells = 4.0 * static_cast<double>(points.size()) + 16.0;
    const double span_x = static_cast<double>(max_x_) - min_x_;
    const double span_y = static_cast<double>(max_y_) - min_y_;
    cell_ = std::max(cell, std::sqrt(span_x * span_y / max_cells));
    cell_ = std::max({cell_, span_x / max_cells, span_y / max_cells});
    cols_ = static_cast<int>(span_x / cell_) + 1;
    rows_ = static_cast<int>(span_y / cell_) + 1;
    start_.assign(static_cast<std::size_t>(cols_) * rows_ + 1, 0);
    std::vector<int> cell_of(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      cell_of[i] = cellIndex(points[i].x, points[i].y);
      ++start_[static_cast<std::size_t>(cell_of[i]) + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(points.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) items_[fill[cell_of[i]]++] = static_cast<int>(i);
  }

  /// Calls f(index) for every point in the cells overlapping the square [x - r, x + r] x [y - r, y + r].
  template <typename F>
  void forEachNear(float x, float y, double r, F&& f) const {
    if (items_.empty()) return;
    const int c0 = clampCol(std::floor((x - r - min_x_) / cell_));
    const int c1 = clampCol(std::floor((x + r - min_x_) / cell_));
    const int r0 = clampRow(std::floor((y - r - min_y_) / cell_));
    const int r1 = clampRow(std::floor((y + r - min_y_) / cell_));
    for (int row = r0; row <= r1; ++row) {
      for (int col = c0; col <= c1; ++col) {
        const std::size_t c = static_cast<std::size_t>(row) * cols_ + col;
        for (int k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
      }
    }
  }

 private:
  int cellIndex(float x, float y) const {
    const int col = clampCol(std::floor((x - min_x_) / cell_));
    const int row = clampRow(std::floor((y - min_y_) / cell_));
    return row * cols_ + col;
  }
  int clampCol(double c) const { return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cols_ - 1))); }
  int clampRow(double r) const { return static_cast<int>(std::clamp(r, 0.0, static_cast<double>(rows_ - 1))); }

  float min_x_ = 0, max_x_ = 0, min_y_ = 0, max_y_ = 0;
  double cell_ = 1.0;
  int cols_ = 0, rows_ = 0;
  std::vector<int> start_;
  std::vector<int> items_;
};

std::vector<cv::Point2f> positions(const FeatureSet& set) {
  std::vector<cv::Point2f> p;
  p.reserve(set.keypoints.size());
  for (const Keypoint& k : set.keypoints) p.emplace_back(k.x, k.y);
  return p;
}

double median(std::vector<double>& values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

/// Drops matches whose displacement disagrees with the median of their neighbours' (see MatchParams).
std::vector<Match> consistentMatches(const std::vector<Match>& matches, const std::vector<cv::Point2f>& before,
                                     const std::vector<cv::Point2f>& after, const MatchParams& params) {
  std::vector<cv::Point2f> origin(matches.size());
  std::vector<cv::Point2d> v(matches.size());
  for (std::size_t k = 0; k < matches.size(); ++k) {
    origin[k] = before[matches[k].before];
    v[k] = cv::Point2d(after[matches[k].after].x - origin[k].x, after[matches[k].after].y - origin[k].y);
  }
  const PointGrid grid(origin, params.consistency_radius_px);
  const double r2 = params.consistency_radius_px * params.consistency_radius_px;
  std::vector<Match> kept;
  std::vector<double> vx, vy;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    vx.clear();
    vy.clear();
    grid.forEachNear(origin[k].x, origin[k].y, params.consistency_radius_px, [&](int j) {
      if (static_cast<std::size_t>(j) == k) return;
      const double dx = origin[j].x - origin[k].x, dy = origin[j].y - origin[k].y;
      if (dx * dx + dy * dy > r2) return;
      vx.push_back(v[j].x);
      vy.push_back(v[j].y);
    });
    if (static_cast<int>(vx.size()) >= params.consistency_min_neighbours) {
      const double mx = median(vx), my = median(vy);
      if (std::hypot(v[k].x - mx, v[k].y - my) > params.consistency_tolerance_px) continue;
    }
    kept.push_back(matches[k]);
  }
  return kept;
}

/// The guided second pass: see MatchParams::guided.
std::vector<Match> guidedMatches(std::vector<Match> accepted, const FeatureSet& before, const FeatureSet& after,
                                 const std::vector<cv::Point2f>& pb, const std::vector<cv::Point2f>& pa,
                                 const MatchParams& params) {
  if (accepted.empty()) return accepted;
  std::vector<char> before_used(pb.size(), 0), after_used(pa.size(), 0);
  std::vector<cv::Point2f> origin;
  for (const Match& m : accepted) {
    before_used[m.before] = after_used[m.after] = 1;
    origin.push_back(pb[m.before]);
  }
  const PointGrid matched_grid(origin, params.guided_neighbourhood_px);
  const PointGrid after_grid(pa, params.guided_radius_px);
  const double n2 = params.guided_neighbourhood_px * params.guided_neighbourhood_px;
  const double r2 = params.guided_radius_px * params.guided_radius_px;
  const float max_d2 = static_cast<float>(params.guided_max_distance * params.guided_max_distance);
  std::vector<Match> candidates;
  std::vector<double> vx, vy;
  for (std::size_t i = 0; i < pb.size(); ++i) {
    if (before_used[i]) continue;
    vx.clear();
    vy.clear();
    matched_grid.forEachNear(pb[i].x, pb[i].y, params.guided_neighbourhood_px, [&](int k) {
      const double dx = origin[k].x - pb[i].x, dy = origin[k].y - pb[i].y;
      if (dx * dx + dy * dy > n2) return;
      const Match& m = accepted[k];
      vx.push_back(pa[m.after].x - pb[m.before].x);
      vy.push_back(pa[m.after].y - pb[m.before].y);
    });
    if (static_cast<int>(vx.size()) < params.guided_min_neighbours) continue;
    const float px = static_cast<float>(pb[i].x + median(vx)), py = static_cast<float>(pb[i].y + median(vy));
    const float* di = before.descriptors.ptr<float>(static_cast<int>(i));
    int best = -1;
    float best_d = max_d2;
    after_grid.forEachNear(px, py, params.guided_radius_px, [&](int j) {
      if (after_used[j]) return;
      const double dx = pa[j].x - px, dy = pa[j].y - py;
      if (dx * dx + dy * dy > r2) return;
      const float d = cv::hal::normL2Sqr_(di, after.descriptors.ptr<float>(j), kDescriptorSize);
      if (d < best_d) {
        best_d = d;
        best = j;
      }
    });
    if (best >= 0) candidates.push_back(Match{static_cast<int>(i), best, std::sqrt(best_d)});
  }
  // Two before-keypoints may claim one after-keypoint: the closer descriptor wins.
  std::sort(candidates.begin(), candidates.end(), [](const Match& a, const Match& b) { return a.distance < b.distance; });
  for (const Match& c : candidates) {
    if (after_used[c.after]) continue;
    after_used[c.after] = 1;
    accepted.push_back(c);
  }
  std::sort(accepted.begin(), accepted.end(), [](const Match& a, const Match& b) { return a.before < b.before; });
  return accepted;
}

}  // namespace

MatchStrategy parseMatchStrategy(const std::string& name) {
  if (name == "plain") return MatchStrategy::kPlain;
  if (name == "ratio") return MatchStrategy::kRatio;
  if (name == "mutual") return MatchStrategy::kMutual;
  if (name == "ratio_mutual") return MatchStrategy::kRatioMutual;
  throw ConfigError("matching.strategy", "must be one of plain, ratio, mutual, ratio_mutual, got '" + name + "'");
}

std::string toString(MatchStrategy strategy) {
  switch (strategy) {
    case MatchStrategy::kPlain:
      return "plain";
    case MatchStrategy::kRatio:
      return "ratio";
    case MatchStrategy::kMutual:
      return "mutual";
    case MatchStrategy::kRatioMutual:
      return "ratio_mutual";
  }
  return "unknown";
}

void MatchParams::validate() const {
  if (strategy != MatchStrategy::kPlain && strategy != MatchStrategy::kRatio && strategy != MatchStrategy::kMutual &&
      strategy != MatchStrategy::kRatioMutual) {
    throw ConfigError("matching.strategy",
                      mustBe("one of plain, ratio, mutual, ratio_mutual", static_cast<int>(strategy)));
  }
  if (!(ratio > 0.0 && ratio <= 1.0)) throw ConfigError("matching.ratio", mustBe("in (0, 1]", ratio));
  if (!std::isfinite(search_radius_px) || search_radius_px > 1e6) {
    throw ConfigError("matching.search_radius_px", mustBe("<= 1e6 (<= 0 searches the whole frame)", search_radius_px));
  }
  if (!std::isfinite(max_displacement_px)) {
    throw ConfigError("matching.max_displacement_px", mustBe("finite (<= 0 disables the check)", max_displacement_px));
  }
  if (!(consistency_radius_px > 0.0 && consistency_radius_px <= 1e6)) {
    throw ConfigError("matching.consistency_radius_px", mustBe("in (0, 1e6]", consistency_radius_px));
  }
  if (consistency_min_neighbours < 1 || consistency_min_neighbours > 100000) {
    throw ConfigError("matching.consistency_min_neighbours", mustBe("in [1, 100000]", consistency_min_neighbours));
  }
  if (!(consistency_tolerance_px > 0.0 && consistency_tolerance_px <= 1e6)) {
    throw ConfigError("matching.consistency_tolerance_px", mustBe("in (0, 1e6]", consistency_tolerance_px));
  }
  if (!(guided_neighbourhood_px > 0.0 && guided_neighbourhood_px <= 1e4)) {
    throw ConfigError("matching.guided_neighbourhood_px", mustBe("in (0, 1e4]", guided_neighbourhood_px));
  }
  if (guided_min_neighbours < 1 || guided_min_neighbours > 10000) {
    throw ConfigError("matching.guided_min_neighbours", mustBe("in [1, 10000]", guided_min_neighbours));
  }
  if (!(guided_radius_px > 0.0 && guided_radius_px <= 100.0)) {
    throw ConfigError("matching.guided_radius_px", mustBe("in (0, 100]", guided_radius_px));
  }
  if (!(guided_max_distance > 0.0 && guided_max_distance <= 1e4)) {
    throw ConfigError("matching.guided_max_distance", mustBe("in (0, 1e4]", guided_max_distance));
  }
}

FeatureMatcher::FeatureMatcher(const MatchParams& params) : params_(params) { params_.validate(); }

MatchResult FeatureMatcher::match(const FeatureSet& before, const FeatureSet& after) const {
  const std::string bad_before = before.validationError();
  if (!bad_before.empty()) throw std::invalid_argument("FeatureMatcher::match: before frame: " + bad_before);
  const std::string bad_after = after.validationError();
  if (!bad_after.empty()) throw std::invalid_argument("FeatureMatcher::match: after frame: " + bad_after);

  const int nb = static_cast<int>(before.size());
  const int na = static_cast<int>(after.size());
  const std::vector<cv::Point2f> pb = positions(before);
  const std::vector<cv::Point2f> pa = positions(after);
  constexpr float kInf = std::numeric_limits<float>::infinity();

  // Squared distances throughout; one pass fills the forward nearest/second nearest and, because the
  // candidate relation (|p_before - p_after| <= r) is symmetric, the backward nearest too.
  std::vector<int> best(nb, -1);
  std::vector<float> d1(nb, kInf), d2(nb, kInf);
  std::vector<int> back_best(na, -1);
  std::vector<float> back_d(na, kInf);

  const bool bounded = params_.search_radius_px > 0.0;
  const double radius = params_.search_radius_px;
  const double r2 = radius * radius;
  const PointGrid grid(bounded ? pa : std::vector<cv::Point2f>(), bounded ? radius : 1.0);

  for (int i = 0; i < nb; ++i) {
    const float* di = before.descriptors.ptr<float>(i);
    auto consider = [&](int j) {
      const float d = cv::hal::normL2Sqr_(di, after.descriptors.ptr<float>(j), kDescriptorSize);
      if (d < d1[i]) {
        d2[i] = d1[i];
        d1[i] = d;
        best[i] = j;
      } else if (d < d2[i]) {
        d2[i] = d;
      }
      if (d < back_d[j]) {
        back_d[j] = d;
        back_best[j] = i;
      }
    };
    if (bounded) {
      const cv::Point2f p = pb[i];
      grid.forEachNear(p.x, p.y, radius, [&](int j) {
        const double dx = static_cast<double>(pa[j].x) - p.x, dy = static_cast<double>(pa[j].y) - p.y;
        if (dx * dx + dy * dy <= r2) consider(j);
      });
    } else {
      for (int j = 0; j < na; ++j) consider(j);
    }
  }

  const bool use_ratio = params_.strategy == MatchStrategy::kRatio || params_.strategy == MatchStrategy::kRatioMutual;
  const bool use_mutual = params_.strategy == MatchStrategy::kMutual || params_.strategy == MatchStrategy::kRatioMutual;
  const float ratio2 = static_cast<float>(params_.ratio * params_.ratio);
  const bool limit_motion = params_.max_displacement_px > 0.0;
  const double max_d2 = params_.max_displacement_px * params_.max_displacement_px;

  std::vector<Match> accepted;
  for (int i = 0; i < nb; ++i) {
    const int j = best[i];
    if (j < 0) continue;
    if (use_ratio && d2[i] != kInf && !(d1[i] < ratio2 * d2[i])) continue;
    if (use_mutual && back_best[j] != i) continue;
    if (limit_motion) {
      const double dx = static_cast<double>(pa[j].x) - pb[i].x, dy = static_cast<double>(pa[j].y) - pb[i].y;
      if (dx * dx + dy * dy > max_d2) continue;
    }
    accepted.push_back(Match{i, j, std::sqrt(d1[i])});
  }
  if (params_.consistency_check) accepted = consistentMatches(accepted, pb, pa, params_);
  if (params_.guided) accepted = guidedMatches(std::move(accepted), before, after, pb, pa, params_);

  MatchResult result;
  result.matches = std::move(accepted);
  std::vector<char> before_used(nb, 0), after_used(na, 0);
  for (const Match& m : result.matches) {
    before_used[m.before] = 1;
    after_used[m.after] = 1;
  }
  for (int i = 0; i < nb; ++i) {
    if (!before_used[i]) result.unmatched_before.push_back(i);
  }
  for (int j = 0; j < na; ++j) {
    if (!after_used[j]) result.unmatched_after.push_back(j);
  }
  return result;
}

}  // namespace vision
}  // namespace visual_collision_learning
