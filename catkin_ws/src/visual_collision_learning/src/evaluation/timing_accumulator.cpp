#include "visual_collision_learning/evaluation/timing_accumulator.h"

#include "visual_collision_learning/evaluation/error_statistics.h"
#include "visual_collision_learning/evaluation/reach_accumulator.h"

#include <algorithm>
#include <cmath>

namespace visual_collision_learning {
namespace evaluation {

namespace {

/// part / whole, NaN when whole <= 0 or either is not a number.
double ratio(double part, double whole) { return whole > 0 ? part / whole : std::nan(""); }

bool isClosedLoop(const std::string& phase) { return phase == kReachingPhase || phase == kAvoidancePhase; }

}  // namespace

bool TimingAccumulator::Phase::holds(std::int64_t stamp_ns) const {
  const auto start_ns = end_ns - static_cast<std::int64_t>(std::llround(wall_s * 1e9));
  return stamp_ns >= start_ns && stamp_ns <= end_ns;
}

bool TimingAccumulator::inClosedLoopPhase(std::int64_t stamp_ns) const {
  return std::any_of(phases_.begin(), phases_.end(),
                     [&](const auto& kv) { return isClosedLoop(kv.first) && kv.second.holds(stamp_ns); });
}

std::vector<double> TimingAccumulator::closedLoopSteps() const {
  std::vector<CommandTiming> sorted = commands_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const CommandTiming& a, const CommandTiming& b) { return a.stamp_ns < b.stamp_ns; });
  std::vector<double> steps_ms;
  for (const auto& kv : phases_) {
    if (!isClosedLoop(kv.first)) continue;
    const CommandTiming* previous = nullptr;  // the phase's previous command
    for (const CommandTiming& c : sorted) {
      if (!kv.second.holds(c.stamp_ns)) continue;
      if (previous && previous->relative && c.relative) steps_ms.push_back(1e-6 * (c.stamp_ns - previous->stamp_ns));
      previous = &c;
    }
  }
  return steps_ms;
}

Json TimingAccumulator::block(double wall_s) const {
  std::vector<double> feature_ms, sift_ms, closed_loop_sift_ms;
  std::uint32_t workers = 0;
  for (const FrameTiming& f : frames_) {
    feature_ms.push_back(f.processing_ms);
    sift_ms.push_back(f.sift_ms);
    if (inClosedLoopPhase(f.stamp_ns)) closed_loop_sift_ms.push_back(f.sift_ms);
    workers = std::max(workers, std::max<std::uint32_t>(f.workers, 1));
  }
  Json timing = Json::object();
  timing["wall_s"] = wall_s;
  const double frames = static_cast<double>(frames_.size());
  timing["frames"] = frames;
  const double fe = upperMedian(feature_ms), bd = upperMedian(body_ms_), sift = upperMedian(sift_ms);
  timing["feature_extraction_ms"] = fe;
  timing["body_detection_ms"] = bd;
  timing["pipeline_ms"] = fe + bd;
  timing["bare_sift_ms"] = sift;
  timing["pipeline_to_sift_ratio"] = ratio(fe + bd, sift);

  const double frames_per_s = ratio(frames, wall_s);
  timing["frames_per_s"] = frames_per_s;
  timing["workers"] = workers > 0 ? static_cast<double>(workers) : std::nan("");
  timing["cores"] = cores_ > 0 ? static_cast<double>(cores_) : std::nan("");
  const unsigned busy = cores_ > 0 ? std::min<unsigned>(workers, cores_) : workers;
  const double floor = busy > 0 ? ratio(busy * 1000.0, sift) : std::nan("");
  timing["sift_floor_frames_per_s"] = floor;
  timing["frame_rate_to_sift_floor"] = ratio(frames_per_s, floor);

  const std::vector<double> steps = closedLoopSteps();
  const double latency = upperMedian(steps), closed_loop_sift = upperMedian(closed_loop_sift_ms);
  Json closed_loop = Json::object();
  closed_loop["steps"] = static_cast<double>(steps.size());
  closed_loop["median_ms"] = latency;
  closed_loop["p90_ms"] = percentile(steps, 0.9);
  closed_loop["bare_sift_ms"] = closed_loop_sift;
  closed_loop["latency_to_sift_ratio"] = ratio(latency, closed_loop_sift);
  timing["closed_loop"] = closed_loop;

  Json phases = Json::object();
  for (const auto& kv : phases_) {
    const Phase& phase = kv.second;
    const auto in_phase = std::count_if(frames_.begin(), frames_.end(),
                                        [&](const FrameTiming& f) { return phase.holds(f.stamp_ns); });
    Json p = Json::object();
    p["wall_s"] = phase.wall_s;
    p["commands"] = phase.commands;
    p["frames"] = static_cast<double>(in_phase);
    p["frames_per_s"] = ratio(static_cast<double>(in_phase), phase.wall_s);
    phases[kv.first] = p;
  }
  timing["phases"] = phases;
  return timing;
}

}  // namespace evaluation
}  // namespace visual_collision_learning
