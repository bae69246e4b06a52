#include "visual_collision_learning/vision/mean_shift.h"

#include "visual_collision_learning/vision/config_error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace visual_collision_learning {
namespace vision {

namespace {

using Vec4 = std::array<double, 4>;
using Cell = std::array<std::int64_t, 4>;

double squaredDistance(const Vec4& a, const Vec4& b) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return s;
}

struct CellHash {
  std::size_t operator()(const Cell& c) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::int64_t v : c) h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

/// Indices of 4-D points hashed by the cube of side `cell` that holds them.
class HashGrid4 {
 public:
  explicit HashGrid4(double cell) : cell_(cell) {}

  Cell cellOf(const Vec4& x) const {
    Cell c;
    for (int k = 0; k < 4; ++k) c[k] = static_cast<std::int64_t>(std::floor(x[k] / cell_));
    return c;
  }
  void insert(const Vec4& x, int index) { cells_[cellOf(x)].push_back(index); }

  /// Calls f(index) for every point in cell `c`, in insertion order.
  template <typename F>
  void forEachInCell(const Cell& c, F&& f) const {
    const auto it = cells_.find(c);
    if (it == cells_.end()) return;
    for (int index : it->second) f(index);
  }

  /// Calls f(index) for every point in the 3^4 cells around (and including) `c`, in a fixed order.
  template <typename F>
  void forEachAround(const Cell& c, F&& f) const {
    Cell q;
    for (int a = -1; a <= 1; ++a) {
      q[0] = c[0] + a;
      for (int b = -1; b <= 1; ++b) {
        q[1] = c[1] + b;
        for (int d = -1; d <= 1; ++d) {
          q[2] = c[2] + d;
          for (int e = -1; e <= 1; ++e) {
            q[3] = c[3] + e;
            const auto it = cells_.find(q);
            if (it == cells_.end()) continue;
            for (int index : it->second) f(index);
          }
        }
      }
    }
  }

 private:
  double cell_;
  std::unordered_map<Cell, std::vector<int>, CellHash> cells_;
};

/// exp(-d2 / 2) on [0, support^2], tabulated with linear interpolation (relative error < 1e-6): a mean
/// shift over thousands of points spends most of its time in the kernel.
class GaussianTable {
 public:
  explicit GaussianTable(double support) : max_d2_(support * support), step_(max_d2_ / kSize) {
    values_.resize(kSize + 2);
    for (int k = 0; k <= kSize + 1; ++k) values_[k] = std::exp(-0.5 * k * step_);
  }
  double operator()(double d2) const {
    const double t = d2 / step_;
    const int k = static_cast<int>(t);
    const double f = t - k;
    return values_[k] + f * (values_[k + 1] - values_[k]);
  }

 private:
  static constexpr int kSize = 8192;
  double max_d2_;
  double step_;
  std::vector<double> values_;
};

}  // namespace

void MeanShiftParams::validate() const {
  if (kernel != MeanShiftKernel::kFlat && kernel != MeanShiftKernel::kGaussian) {
    throw ConfigError("mean_shift.kernel", mustBe("flat or gaussian", static_cast<int>(kernel)));
  }
  if (!(displacement_bandwidth_px > 0.0 && displacement_bandwidth_px <= 1e6)) {
    throw ConfigError("mean_shift.displacement_bandwidth_px", mustBe("in (0, 1e6]", displacement_bandwidth_px));
  }
  if (!(position_bandwidth_px > 0.0 && position_bandwidth_px <= 1e6)) {
    throw ConfigError("mean_shift.position_bandwidth_px", mustBe("in (0, 1e6]", position_bandwidth_px));
  }
  if (!(gaussian_support >= 1.0 && gaussian_support <= 10.0)) {
    throw ConfigError("mean_shift.gaussian_support", mustBe("in [1, 10]", gaussian_support));
  }
  if (max_iterations < 1 || max_iterations > 100000) {
    throw ConfigError("mean_shift.max_iterations", mustBe("in [1, 100000]", max_iterations));
  }
  if (!(convergence_tolerance > 0.0 && convergence_tolerance < 1.0)) {
    throw ConfigError("mean_shift.convergence_tolerance", mustBe("in (0, 1)", convergence_tolerance));
  }
  if (!(merge_distance > 0.0 && merge_distance <= 10.0)) {
    throw ConfigError("mean_shift.merge_distance", mustBe("in (0, 10]", merge_distance));
  }
  if (!(early_stop_distance >= 0.0 && early_stop_distance < merge_distance)) {
    throw ConfigError("mean_shift.early_stop_distance", mustBe("in [0, merge_distance)", early_stop_distance));
  }
}

MeanShift::MeanShift(const MeanShiftParams& params) : params_(params) { params_.validate(); }

MeanShiftResult MeanShift::cluster(const std::vector<MotionPoint>& points) const {
  MeanShiftResult result;
  const int n = static_cast<int>(points.size());
  if (n == 0) return result;

  // Scale each part by its bandwidth: the mean shift below runs with unit bandwidth.
  const double hv = params_.displacement_bandwidth_px;
  const double hp = params_.position_bandwidth_px;
  std::vector<Vec4> x(n);
  for (int i = 0; i < n; ++i) {
    const MotionPoint& p = points[i];
    x[i] = Vec4{p.displacement.x / hv, p.displacement.y / hv, p.position.x / hp, p.position.y / hp};
    for (double c : x[i]) {
      if (!std::isfinite(c)) {
        std::ostringstream s;
        s << "MeanShift::cluster: point " << i << " has a non-finite coordinate";
        throw std::invalid_argument(s.str());
      }
    }
  }

  const bool flat = params_.kernel == MeanShiftKernel::kFlat;
  const double support = flat ? 1.0 : params_.gaussian_support;
  const double support2 = support * support;
  const GaussianTable gaussian(flat ? 1.0 : support);
  HashGrid4 grid(support);
  for (int i = 0; i < n; ++i) grid.insert(x[i], i);

  // Climb from every point. The candidates (points of the 3^4 cells around y) are gathered into a
  // contiguous buffer and reused while y stays in the same cell, which it mostly does.
  const double tol2 = params_.convergence_tolerance * params_.convergence_tolerance;
  // Ends of converged climbs, hashed by cells of twice the early-stop distance; only y's own cell is
  // searched, so a few chances to stop early are missed (the climb then simply converges), never taken wrongly.
  const bool early_stop = params_.early_stop_distance > 0.0;
  const double stop2 = params_.early_stop_distance * params_.early_stop_distance;
  HashGrid4 ends(early_stop ? 2.0 * params_.early_stop_distance : 1.0);
  std::vector<Vec4> converged(n);
  std::vector<Vec4> candidates;
  for (int i = 0; i < n; ++i) {
    Vec4 y = x[i];
    Cell gathered_cell{};
    bool have_candidates = false;
    bool stopped_early = false;
    for (int it = 0; it < params_.max_iterations; ++it) {
      ++result.iterations;
      const Cell c = grid.cellOf(y);
      if (!have_candidates || c != gathered_cell) {
        candidates.clear();
        grid.forEachAround(c, [&](int j) { candidates.push_back(x[j]); });
        gathered_cell = c;
        have_candidates = true;
      }
      Vec4 sum{0.0, 0.0, 0.0, 0.0};
      double weight = 0.0;
      for (const Vec4& xj : candidates) {
        const double d2 = squaredDistance(y, xj);
        if (d2 > support2) continue;
        const double w = flat ? 1.0 : gaussian(d2);
        for (int k = 0; k < 4; ++k) sum[k] += w * xj[k];
        weight += w;
      }
      if (weight <= 0.0) break;  // cannot happen (the mean keeps a point within the support), kept as a guard
      Vec4 next;
      for (int k = 0; k < 4; ++k) next[k] = sum[k] / weight;
      const double shift2 = squaredDistance(next, y);
      y = next;
      if (shift2 < tol2) break;
      if (early_stop) {
        int end = -1;
        ends.forEachInCell(ends.cellOf(y), [&](int j) {
          if (end < 0 && squaredDistance(converged[j], y) < stop2) end = j;
        });
        if (end >= 0) {
          y = converged[end];
          stopped_early = true;
          break;
        }
      }
    }
    converged[i] = y;
    if (early_stop && !stopped_early) ends.insert(y, i);
  }

  // Merge modes greedily in point order: a mode joins the first-created cluster whose first mode lies
  // within merge_distance, else it starts a cluster.
  const double merge2 = params_.merge_distance * params_.merge_distance;
  HashGrid4 seeds(params_.merge_distance);
  std::vector<Vec4> seed_modes;
  std::vector<int> label(n, -1);
  for (int i = 0; i < n; ++i) {
    int chosen = -1;
    seeds.forEachAround(seeds.cellOf(converged[i]), [&](int s) {
      if ((chosen < 0 || s < chosen) && squaredDistance(seed_modes[s], converged[i]) < merge2) chosen = s;
    });
    if (chosen < 0) {
      chosen = static_cast<int>(seed_modes.size());
      seed_modes.push_back(converged[i]);
      seeds.insert(converged[i], chosen);
    }
    label[i] = chosen;
  }

  const int m = static_cast<int>(seed_modes.size());
  std::vector<int> size(m, 0);
  std::vector<Vec4> mean(m, Vec4{0.0, 0.0, 0.0, 0.0});
  for (int i = 0; i < n; ++i) {
    ++size[label[i]];
    for (int k = 0; k < 4; ++k) mean[label[i]][k] += converged[i][k];
  }
  // Order clusters by size, largest first; clusters were created in order of their first point, which
  // breaks ties.
  std::vector<int> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> rank(m);
  for (int r = 0; r < m; ++r) rank[order[r]] = r;

  result.modes.resize(m);
  result.cluster_sizes.resize(m);
  for (int c = 0; c < m; ++c) {
    const int r = rank[c];
    const double s = static_cast<double>(size[c]);
    result.cluster_sizes[r] = size[c];
    result.modes[r].displacement = cv::Point2d(mean[c][0] / s * hv, mean[c][1] / s * hv);
    result.modes[r].position = cv::Point2d(mean[c][2] / s * hp, mean[c][3] / s * hp);
  }
  result.labels.resize(n);
  for (int i = 0; i < n; ++i) result.labels[i] = rank[label[i]];
  return result;
}

}  // namespace vision
}  // namespace visual_collision_learning
