#include "visual_collision_learning/evaluation/error_statistics.h"

#include <algorithm>
#include <cmath>

namespace visual_collision_learning {
namespace evaluation {

double upperMedian(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<std::size_t>(p * values.size()))];
}

double rate(int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : std::nan(""); }

ErrorSummary summarize(const std::vector<double>& errors) {
  return {static_cast<int>(errors.size()), upperMedian(errors), percentile(errors, 0.9)};
}

}  // namespace evaluation
}  // namespace visual_collision_learning
