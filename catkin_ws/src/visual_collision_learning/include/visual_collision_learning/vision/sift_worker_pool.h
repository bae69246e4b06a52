#pragma once

#include "visual_collision_learning/vision/feature_set.h"
#include "visual_collision_learning/vision/sift_extractor.h"

#include <opencv2/core.hpp>

#include <any>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace visual_collision_learning {
namespace vision {

/// Parameters of a SiftWorkerPool.
struct SiftWorkerPoolConfig {
  SiftParams sift;      ///< the same for every worker
  int workers = 1;      ///< SIFT threads, each with its own extractor; in [0, 64]; 0 = the machine's cores
                        ///< (std::thread::hardware_concurrency())
  int max_pending = 0;  ///< bound on jobs submitted but not yet delivered (queued, running, or done and waiting for
                        ///< an earlier one); >= 0; 0 = 2 * workers + 2

  /// Throws ConfigError naming the first field out of range ("sift_pool.workers", "sift_pool.max_pending", or the
  /// SiftParams field).
  void validate() const;
};

/// One frame to extract.
struct SiftJob {
  /// 8-bit mono, RGB or RGBA, as SiftExtractor::extract takes. The pool keeps this header (and so a reference-counted
  /// buffer) until the result is delivered; a Mat over foreign memory (e.g. cv_bridge::toCvShare) must have that
  /// memory kept alive by `payload`.
  cv::Mat image;
  /// Whatever the caller needs back with the result (e.g. the message the image came from); never looked at.
  std::any payload;
};

/// The outcome of one job, delivered in submission order.
struct SiftResult {
  std::uint64_t sequence = 0;  ///< 0 for the first job submitted, then 1, 2, ...
  std::any payload;            ///< the job's payload, moved back
  cv::Mat image;               ///< the job's image header
  FeatureSet features;         ///< empty when `error` is set
  double sift_ms = 0.0;        ///< OpenCV's bare detectAndCompute [ms]
  double total_ms = 0.0;       ///< the whole SiftExtractor::extract on the worker, without time queued [ms]
  std::string error;           ///< what() of the exception extract threw; empty on success

  bool ok() const { return error.empty(); }
};

/// SIFT of a stream of frames on several threads, results delivered strictly in the order the frames were submitted.
///
/// Each worker owns a SiftExtractor (cv::SIFT is not re-entrant) and takes the oldest queued job. A result that is
/// ready before an earlier one waits for it; a job whose extraction throws yields a result with `error` set, in its
/// place, so nothing stalls. The `on_result` callback runs on a worker thread, one call at a time, in sequence order;
/// it must not throw and must not call submit() (it would wait for room that only its own return makes).
///
/// Bounded: at most `max_pending` jobs are submitted and not yet delivered; submit() waits for room and never drops
/// a frame (a dropped frame breaks a before/after pair downstream). stop() (and the destructor) wakes a waiting
/// submit(), which then returns false.
///
/// OpenCV's own threading (TBB in Debian's OpenCV 4.6) is left at its default, deliberately: on this 2-core machine
/// (BM_SiftWorkerPool, 640x480 synthetic frames) two workers gave 12.6 frames/s at the default against 11.6 with
/// cv::setNumThreads(1) and 10.4 with setNumThreads(2), while a lone frame, as in the closed-loop phases, drops from
/// 10.4 to 6.6 frames/s when forced to one thread; the setting is also process-wide (every nodelet of a manager).
///
/// All public functions are thread-safe, except that the destructor must not race with other calls.
class SiftWorkerPool {
 public:
  using ResultCallback = std::function<void(SiftResult&&)>;

  /// Starts the workers. @throws ConfigError when config is out of range; std::invalid_argument when on_result is
  /// empty.
  SiftWorkerPool(const SiftWorkerPoolConfig& config, ResultCallback on_result);
  /// stop(), then joins the workers: an extraction already running finishes, but its result is not delivered.
  ~SiftWorkerPool();

  SiftWorkerPool(const SiftWorkerPool&) = delete;
  SiftWorkerPool& operator=(const SiftWorkerPool&) = delete;

  /// Queues a job, first waiting while `max_pending` jobs are pending.
  /// @return true when queued; false when the pool is stopped (before or while waiting), and the job is dropped.
  bool submit(SiftJob job);

  /// Waits until every job submitted so far has been delivered (its callback returned), or the pool is stopped.
  void waitIdle();

  /// Stops accepting jobs and wakes waiting submit() and waitIdle() calls. Jobs queued and not yet started are
  /// discarded, results not yet delivered are dropped and the callback is not called again (a call in progress
  /// completes). Does not wait for the workers; idempotent.
  void stop();

  /// Number of worker threads (config.workers, or the machine's cores when that was 0).
  int workers() const { return static_cast<int>(threads_.size()); }
  /// The bound on pending jobs actually used.
  int maxPending() const { return max_pending_; }

 private:
  struct Queued {
    std::uint64_t sequence;
    SiftJob job;
  };

  void run(SiftExtractor extractor);
  /// With lock held: delivers ready results in order unless another thread already does.
  void deliverReady(std::unique_lock<std::mutex>& lock);

  ResultCallback on_result_;
  int max_pending_ = 1;

  std::mutex mutex_;
  std::condition_variable work_cv_;  // a job was queued, or stop
  std::condition_variable room_cv_;  // a result was delivered (room for a submit, or idle), or stop
  std::deque<Queued> queue_;
  std::map<std::uint64_t, SiftResult> done_;  // finished, waiting for earlier sequences
  std::uint64_t next_sequence_ = 0;           // of the next submit()
  std::uint64_t next_delivery_ = 0;           // the sequence the callback gets next
  bool delivering_ = false;                   // a worker is inside the delivery loop
  bool stopped_ = false;

  std::vector<std::thread> threads_;
};

}  // namespace vision
}  // namespace visual_collision_learning
