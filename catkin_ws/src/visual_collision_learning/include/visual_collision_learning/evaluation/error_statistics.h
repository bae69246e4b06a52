#pragma once

#include <limits>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// The element at index n/2 of the sorted values (for an even n the upper of the two middle ones), as
/// metrics.json has always written medians; NaN when empty.
double upperMedian(std::vector<double> values);

/// Nearest rank, as metrics.json has always written percentiles: sorted[min(n - 1, floor(p n))], p in [0, 1];
/// NaN when empty. percentile(v, 0.5) == upperMedian(v).
double percentile(std::vector<double> values, double p);

/// part / whole, NaN when whole <= 0.
double rate(int part, int whole);

/// How many errors there were, and their upper median and 90th percentile (NaN when none).
struct ErrorSummary {
  int count = 0;
  double median = std::numeric_limits<double>::quiet_NaN();
  double p90 = std::numeric_limits<double>::quiet_NaN();
};
ErrorSummary summarize(const std::vector<double>& errors);

}  // namespace evaluation
}  // namespace visual_collision_learning
