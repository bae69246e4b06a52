#pragma once

#include "visual_collision_learning/common/json.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// One feature frame as the timing sees it.
struct FrameTiming {
  std::int64_t stamp_ns = 0;  ///< the image's stamp (its render time) [ns]: places the frame in a phase
  double processing_ms = 0;   ///< SIFT and conversion [ms]
  double sift_ms = 0;         ///< of which OpenCV's bare detectAndCompute [ms]
  std::uint32_t workers = 0;  ///< the extractor's SIFT workers (frames it SIFTs at once at most); 0 (old bags): 1
};

/// One motor command (arm/command) as the timing sees it.
struct CommandTiming {
  std::int64_t stamp_ns = 0;  ///< when it was sent [ns] (its header stamp)
  bool relative = false;      ///< RELATIVE (a planner's step) or ABSOLUTE (the driver repositioning the arm)
};

/// The `timing` block of metrics.json: how fast the run went, against what bare SIFT allows.
///
/// Phases are time windows: a phase's done report (addPhase) ends at `end_ns` and lasted `wall_s`, so it ran over
/// [end_ns - wall_s, end_ns]. A frame belongs to the phase whose window holds its stamp, the render time of the
/// image: the frame of a phase's last command is rendered before the phase ends, though it may be SIFTed a little
/// later; that frame is the phase's. Frames outside every window (warm-up, between phases) count in `frames` only.
/// All stamps come from one clock (ros::Time::now() without sim time, on one host or hosts with synced clocks).
///
/// The SIFT floor is the frame rate bare SIFT alone would allow with every worker busy:
/// \f[ f_{floor} = \min(workers, cores) \cdot 1000 / \mathrm{median}(sift\_ms) \f]
/// over all frames of the run. In the open-loop phases the driver keeps both workers SIFTing at once, so those
/// frames' sift_ms (most of the run's) are measured with both cores busy; the closed-loop phases SIFT one frame
/// at a time, slightly faster, which makes the floor if anything stricter.
///
/// Closed-loop steps: in the closed-loop phases (kReachingPhase, kAvoidancePhase) the planner sends one RELATIVE
/// command per step of a `reach` goal and waits for the body observed after it before the next. A step's latency
/// is the time from one RELATIVE command to the next one (commands ordered by stamp) when both lie in the same
/// closed-loop phase window and no ABSOLUTE command came between: the driver repositions the arm with an
/// ABSOLUTE command before every goal (its start posture, and its target posture before that), so a gap that
/// spans one is between goals, not a step.
class TimingAccumulator {
 public:
  void addFrame(const FrameTiming& frame) { frames_.push_back(frame); }
  /// One body observation of the primary matcher: matching, mean shift and selection [ms].
  void addBodyDetection(double processing_ms) { body_ms_.push_back(processing_ms); }
  void addCommand(const CommandTiming& command) { commands_.push_back(command); }
  /// A phase is done: its wall time [s], its commands, and the stamp of its done report [ns] (a later report of
  /// the same phase replaces the earlier).
  void addPhase(const std::string& phase, double wall_s, int commands, std::int64_t end_ns) {
    phases_[phase] = {wall_s, commands, end_ns};
  }
  /// The CPU cores the run could use (the SIFT floor's cap on workers); 0, the default: unknown, no cap.
  void setCores(unsigned cores) { cores_ = cores; }

  /// The block, in this order (NaN, written as null, where a value has no data: no frames, no phase, no step):
  ///  - wall_s; frames (all feature frames of the run);
  ///  - feature_extraction_ms, body_detection_ms, pipeline_ms (their sum), bare_sift_ms (median sift_ms, all
  ///    frames) [ms]: per-frame medians; pipeline_to_sift_ratio = pipeline_ms / bare_sift_ms (per-frame cost);
  ///  - frames_per_s = frames / wall_s;
  ///  - workers (the most any frame reported, 0 read as 1), cores (as set; null when unknown);
  ///    sift_floor_frames_per_s = min(workers, cores) * 1000 / bare_sift_ms (cores unknown: workers);
  ///    frame_rate_to_sift_floor = frames_per_s / sift_floor_frames_per_s (target >= 0.8);
  ///  - closed_loop.{steps, median_ms, p90_ms (step latencies, see above), bare_sift_ms (median sift_ms of the
  ///    frames in the closed-loop phases), latency_to_sift_ratio = median_ms / bare_sift_ms (target <= 1.3)};
  ///  - phases.<name>.{wall_s, commands (the driver's), frames (in its window), frames_per_s = frames / wall_s},
  ///    phases by name.
  /// @param wall_s the run's wall time so far [s]
  Json block(double wall_s) const;

 private:
  struct Phase {
    double wall_s;
    int commands;
    std::int64_t end_ns;
    bool holds(std::int64_t stamp_ns) const;
  };
  /// The latencies [ms] of the closed-loop steps.
  std::vector<double> closedLoopSteps() const;
  bool inClosedLoopPhase(std::int64_t stamp_ns) const;

  std::vector<FrameTiming> frames_;
  std::vector<double> body_ms_;
  std::vector<CommandTiming> commands_;
  std::map<std::string, Phase> phases_;
  unsigned cores_ = 0;
};

}  // namespace evaluation
}  // namespace visual_collision_learning
