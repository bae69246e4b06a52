// The geometric recogniser's cost per frame (issue 8; it sits on the closed loop's path: the planner waits for
// each collision_state): recognize() on a 640 x 480 depth image with 3000 keypoints, of which `above` stand above
// the table (the arm and the box), against 25 obstacle features and 40 contact postures, as the default scene
// learns them; the learner's per-frame static check (3000 reference keypoints against a 3000-keypoint frame) and
// the table fit it does once per session. Run with `make bench`.
#include "visual_collision_learning/collision/contact_geometry.h"
#include "visual_collision_learning/collision/geometric_recognizer.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;

namespace {

constexpr int kW = 640, kH = 480, kKeypoints = 3000;
constexpr double kF = 500.0, kTable = 0.91;

struct Scene {
  std::shared_ptr<collision::DepthImage> depth = std::make_shared<collision::DepthImage>();
  vision::FeatureSet frame;
  std::shared_ptr<collision::ContactGeometry> geometry = std::make_shared<collision::ContactGeometry>();
  Eigen::Vector2d body;

  explicit Scene(int above) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, kW - 1.0f), v(0.0f, kH - 1.0f), d(0.0f, 90.0f);
    depth->width = kW;
    depth->height = kH;
    depth->fx = depth->fy = kF;
    depth->cx = kW / 2.0;
    depth->cy = kH / 2.0;
    depth->depth_m.assign(static_cast<std::size_t>(kW * kH), static_cast<float>(kTable));
    frame.descriptors.create(kKeypoints, vision::kDescriptorSize, CV_32F);
    for (int i = 0; i < kKeypoints; ++i) {
      vision::Keypoint k;
      k.x = u(rng);
      k.y = v(rng);
      k.size = 4.0f;
      frame.keypoints.push_back(k);
      for (int c = 0; c < vision::kDescriptorSize; ++c) frame.descriptors.at<float>(i, c) = d(rng);
      if (i < above) {  // the arm and the box: raised
        depth->depth_m[static_cast<std::size_t>(std::lround(k.y)) * kW + static_cast<std::size_t>(std::lround(k.x))] =
            static_cast<float>(kTable - 0.12);
      }
    }
    geometry->table.normal = Eigen::Vector3d(0, 0, -1);
    geometry->table.offset = kTable;
    for (int i = 0; i < 25; ++i) {  // the box: the first 25 raised keypoints, as learnt
      collision::ObstacleFeature f;
      const vision::Keypoint& k = frame.keypoints[static_cast<std::size_t>(i)];
      f.point = depth->backProject(k.x, k.y, kTable - 0.12);
      f.pixel = Eigen::Vector2d(k.x, k.y);
      for (int c = 0; c < vision::kDescriptorSize; ++c) f.descriptor[static_cast<std::size_t>(c)] = frame.descriptors.at<float>(i, c);
      geometry->obstacle.push_back(f);
    }
    body = Eigen::Vector2d(frame.keypoints[30].x, frame.keypoints[30].y);
    for (int dy = -2; dy <= 2; ++dy) {  // the arm around the body point, for its depth window
      for (int dx = -2; dx <= 2; ++dx) {
        const long x = std::lround(body.x()) + dx, y = std::lround(body.y()) + dy;
        if (x >= 0 && y >= 0 && x < kW && y < kH) depth->depth_m[static_cast<std::size_t>(y * kW + x)] = static_cast<float>(kTable - 0.12);
      }
    }
    const Eigen::Vector3d b = depth->backProject(body.x(), body.y(), kTable - 0.12);
    for (int i = 0; i < 40; ++i) geometry->locus.push_back(b + Eigen::Vector3d(0.001 * i, 0.0, 0.0));
    geometry->revision = collision::ContactGeometry::nextRevision();
  }
};

void BM_GeometricRecognize(benchmark::State& state) {
  Scene scene(static_cast<int>(state.range(0)));
  collision::GeometricRecognizer recognizer(scene.geometry);
  collision::RecognitionContext context;
  context.body_known = true;
  context.body_px = scene.body;
  context.depth = scene.depth;
  bool collision = false;
  for (auto _ : state) {
    const collision::Recognition r = recognizer.recognize(scene.frame, context);
    collision = r.collision;
    benchmark::DoNotOptimize(r);
  }
  state.counters["collision"] = collision ? 1 : 0;
}
BENCHMARK(BM_GeometricRecognize)->Arg(300)->Arg(600)->Arg(1200)->Unit(benchmark::kMillisecond);

void BM_ContactLearningFrame(benchmark::State& state) {
  Scene scene(600);
  collision::ContactGeometryLearner learner;
  learner.addFrame(scene.frame, *scene.depth);
  if (!learner.addContact(scene.body, *scene.depth).empty()) {  // the reference
    state.SkipWithError("no reference frame: the static check would not run");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(learner.addFrame(scene.frame, *scene.depth));
}
BENCHMARK(BM_ContactLearningFrame)->Unit(benchmark::kMillisecond);

void BM_TablePlane(benchmark::State& state) {
  Scene scene(600);
  for (auto _ : state) benchmark::DoNotOptimize(collision::fitTablePlane(*scene.depth, 8, 0.01, 1u));
}
BENCHMARK(BM_TablePlane)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
