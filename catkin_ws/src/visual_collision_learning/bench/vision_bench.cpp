// Vision figures for the notes: SIFT at full and half resolution, alone and on a worker pool, each matcher, mean shift, the whole body detector and the body model's
// single-frame localization on a synthetic 640x480 textured frame pair (a textured rectangle moved by (6, 4) px over a textured
// background, ~2000+ keypoints per frame). Run with `make bench`.
#include "visual_collision_learning/vision/body_detector.h"
#include "visual_collision_learning/vision/body_model.h"
#include "visual_collision_learning/vision/feature_matcher.h"
#include "visual_collision_learning/vision/mean_shift.h"
#include "visual_collision_learning/vision/motion_point.h"
#include "visual_collision_learning/vision/sift_extractor.h"
#include "visual_collision_learning/vision/sift_worker_pool.h"
#include "../test/support/synthetic_texture.h"

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <ctime>
#include <sstream>

namespace vision = visual_collision_learning::vision;

namespace {

using visual_collision_learning::test_support::syntheticTexture;

/// The frame pair and its features, computed once.
struct Fixture {
  cv::Mat before_image, after_image;
  vision::FeatureSet before, after;

  Fixture() {
    const cv::Mat background = syntheticTexture(cv::Size(640, 480), 2024);
    const cv::Mat patch = syntheticTexture(cv::Size(200, 140), 77);
    before_image = background.clone();
    after_image = background.clone();
    patch.copyTo(before_image(cv::Rect(200, 150, 200, 140)));
    patch.copyTo(after_image(cv::Rect(206, 154, 200, 140)));
    vision::SiftExtractor sift;
    before = sift.extract(before_image);
    after = sift.extract(after_image);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void setCounters(benchmark::State& state) {
  state.counters["kp_before"] = static_cast<double>(fixture().before.size());
  state.counters["kp_after"] = static_cast<double>(fixture().after.size());
}

/// Argument: image_scale [%]. One frame at a time, OpenCV's own (TBB) threads as configured by default.
void BM_SiftDetectAndCompute(benchmark::State& state) {
  vision::SiftParams params;
  params.image_scale = 0.01 * static_cast<double>(state.range(0));
  vision::SiftExtractor sift(params);
  const cv::Mat& image = fixture().after_image;
  std::size_t keypoints = 0;
  double sift_ms = 0.0;
  for (auto _ : state) {
    double ms = 0.0;
    vision::FeatureSet f = sift.extract(image, &ms);
    sift_ms += ms;
    keypoints = f.size();
    benchmark::DoNotOptimize(f.keypoints.data());
  }
  state.SetLabel("image_scale " + std::to_string(params.image_scale).substr(0, 4));
  state.counters["keypoints"] = static_cast<double>(keypoints);
  state.counters["sift_ms"] = sift_ms / static_cast<double>(state.iterations());
  setCounters(state);
}
BENCHMARK(BM_SiftDetectAndCompute)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond);

/// The SIFT floor with every worker busy: a batch of 8 frames through a SiftWorkerPool, results in order.
/// Arguments: workers, image_scale [%], OpenCV threads (0: OpenCV's default, else cv::setNumThreads for the run).
void BM_SiftWorkerPool(benchmark::State& state) {
  constexpr int kBatch = 8;
  const Fixture& frames_in = fixture();  // built before any timing, with OpenCV's default threads
  const int opencv_threads = static_cast<int>(state.range(2));
  if (opencv_threads > 0) cv::setNumThreads(opencv_threads);
  vision::SiftWorkerPoolConfig config;
  config.workers = static_cast<int>(state.range(0));
  config.sift.image_scale = 0.01 * static_cast<double>(state.range(1));
  std::atomic<std::size_t> keypoints{0};
  double cpu_ms = 0.0;
  {
    vision::SiftWorkerPool pool(config, [&](vision::SiftResult&& r) { keypoints += r.features.size(); });
    const std::clock_t cpu_start = std::clock();  // the whole process: workers, OpenCV's threads and their spinning
    for (auto _ : state) {
      for (int i = 0; i < kBatch; ++i) {
        pool.submit(vision::SiftJob{i % 2 == 0 ? frames_in.before_image : frames_in.after_image, i});
      }
      pool.waitIdle();
    }
    cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  }
  if (opencv_threads > 0) cv::setNumThreads(-1);  // back to OpenCV's default
  const double frames = static_cast<double>(kBatch) * static_cast<double>(state.iterations());
  state.SetLabel(std::to_string(config.workers) + " workers, image_scale " +
                 std::to_string(config.sift.image_scale).substr(0, 4) + ", OpenCV threads " +
                 (opencv_threads > 0 ? std::to_string(opencv_threads) : "default"));
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["keypoints"] = static_cast<double>(keypoints.load()) / frames;
  state.counters["cpu_ms_per_frame"] = cpu_ms / frames;  // what a frame costs when the cores are the limit
}
BENCHMARK(BM_SiftWorkerPool)
    ->Args({1, 100, 0})
    ->Args({1, 100, 1})
    ->Args({2, 100, 0})
    ->Args({2, 100, 1})
    ->Args({2, 100, 2})
    ->Args({1, 50, 0})
    ->Args({1, 50, 1})
    ->Args({2, 50, 0})
    ->Args({2, 50, 1})
    ->Args({2, 50, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// Arguments: strategy index (plain, ratio, mutual, ratio_mutual), search radius [px] (0 = whole frame).
void BM_Match(benchmark::State& state) {
  vision::MatchParams p;
  p.strategy = static_cast<vision::MatchStrategy>(state.range(0));
  p.search_radius_px = static_cast<double>(state.range(1));
  const vision::FeatureMatcher matcher(p);
  std::size_t matches = 0;
  for (auto _ : state) {
    const vision::MatchResult r = matcher.match(fixture().before, fixture().after);
    matches = r.matches.size();
    benchmark::DoNotOptimize(r.matches.data());
  }
  state.SetLabel(vision::toString(p.strategy) +
                 (p.search_radius_px > 0 ? " r=" + std::to_string(state.range(1)) : " whole frame"));
  state.counters["matches"] = static_cast<double>(matches);
  setCounters(state);
}
BENCHMARK(BM_Match)
    ->Args({0, 0})
    ->Args({3, 0})
    ->Args({0, 60})
    ->Args({1, 60})
    ->Args({2, 60})
    ->Args({3, 60})
    ->Args({3, 30})
    ->Unit(benchmark::kMillisecond);

/// OpenCV's brute-force matcher on the same descriptors, for reference (plain, whole frame).
void BM_OpenCvBruteForceMatch(benchmark::State& state) {
  cv::BFMatcher bf(cv::NORM_L2, false);
  for (auto _ : state) {
    std::vector<cv::DMatch> m;
    bf.match(fixture().before.descriptors, fixture().after.descriptors, m);
    benchmark::DoNotOptimize(m.data());
  }
  setCounters(state);
}
BENCHMARK(BM_OpenCvBruteForceMatch)->Unit(benchmark::kMillisecond);

/// Arguments: kernel (0 flat, 1 Gaussian), h_p [px], Gaussian support [tenths of a bandwidth], early stop
/// (0 off, 1 at 0.05), convergence tolerance [1e-4 bandwidths]. h_v = 1.5 px.
void BM_MeanShift(benchmark::State& state) {
  const vision::MatchResult r = vision::FeatureMatcher().match(fixture().before, fixture().after);
  const std::vector<vision::MotionPoint> points = vision::motionPoints(fixture().before, fixture().after, r.matches);
  vision::MeanShiftParams p;
  p.kernel = state.range(0) == 0 ? vision::MeanShiftKernel::kFlat : vision::MeanShiftKernel::kGaussian;
  p.position_bandwidth_px = static_cast<double>(state.range(1));
  p.gaussian_support = 0.1 * static_cast<double>(state.range(2));
  p.early_stop_distance = state.range(3) == 0 ? 0.0 : 0.05;
  p.convergence_tolerance = 1e-4 * static_cast<double>(state.range(4));
  const vision::MeanShift ms(p);
  vision::MeanShiftResult c;
  for (auto _ : state) {
    c = ms.cluster(points);
    benchmark::DoNotOptimize(c.labels.data());
  }
  std::ostringstream label;
  label << (state.range(0) == 0 ? "flat" : "gaussian") << " h_p=" << p.position_bandwidth_px;
  if (state.range(0) != 0) label << " support=" << p.gaussian_support;
  label << " tol=" << p.convergence_tolerance << (state.range(3) == 0 ? " no early stop" : "");
  state.SetLabel(label.str());
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["clusters"] = static_cast<double>(c.modes.size());
  state.counters["steps_per_point"] = static_cast<double>(c.iterations) / static_cast<double>(points.size());
}
BENCHMARK(BM_MeanShift)
    ->Args({0, 50, 30, 0, 10})  // the default
    ->Args({0, 80, 30, 0, 10})
    ->Args({1, 50, 30, 0, 10})
    ->Args({1, 50, 30, 1, 10})
    ->Args({1, 30, 20, 1, 100})
    ->Unit(benchmark::kMillisecond);

void BM_BodyDetectorOnPrecomputedFeatures(benchmark::State& state) {
  const vision::BodyDetector detector;
  vision::BodyResult r;
  for (auto _ : state) {
    r = detector.detect(fixture().before, fixture().after);
    benchmark::DoNotOptimize(r.position);
  }
  state.counters["found"] = r.found ? 1.0 : 0.0;
  state.counters["members"] = static_cast<double>(r.member_indices.size());
  state.counters["x"] = r.position.x;
  state.counters["y"] = r.position.y;
  setCounters(state);
}
BENCHMARK(BM_BodyDetectorOnPrecomputedFeatures)->Unit(benchmark::kMillisecond);

/// The tracked point's per-frame cost: a model of the patch (its keypoints in the before frame) found in the after
/// frame by voting and a similarity fit, against every keypoint of the frame.
void BM_BodyModelLocalize(benchmark::State& state) {
  std::vector<vision::BodyModelEntry> entries;
  const vision::FeatureSet& before = fixture().before;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const vision::Keypoint& k = before.keypoints[i];
    if (k.x < 205 || k.x > 395 || k.y < 155 || k.y > 285) continue;  // on the patch, not at its border
    vision::BodyModelEntry e;
    e.position = {k.x, k.y};
    e.angle_deg = k.angle;
    e.size = k.size;
    const float* d = before.descriptors.ptr<float>(static_cast<int>(i));
    std::copy(d, d + vision::kDescriptorSize, e.descriptor.begin());
    entries.push_back(e);
  }
  const vision::BodyModel model(entries, {300.0, 220.0}, static_cast<double>(entries.size()));
  vision::BodyLocalization r;
  for (auto _ : state) {
    r = model.localize(fixture().after);
    benchmark::DoNotOptimize(r.position);
  }
  state.counters["model"] = static_cast<double>(model.size());
  state.counters["found"] = r.found ? 1.0 : 0.0;
  state.counters["inliers"] = r.inliers;
  state.counters["dx"] = r.position.x - 300.0;  // the patch moved by (6, 4)
  state.counters["dy"] = r.position.y - 220.0;
  setCounters(state);
}
BENCHMARK(BM_BodyModelLocalize)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
