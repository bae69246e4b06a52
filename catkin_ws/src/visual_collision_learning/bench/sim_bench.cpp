// Simulator figures for the notes: stereo render (both views, depth, labels) at 640x480 and one
// collision-checked command. Run with `make bench`.
#include "visual_collision_learning/sim/simulator.h"

#include <benchmark/benchmark.h>

#include <cmath>

namespace vcl = visual_collision_learning::sim;

namespace {

vcl::SceneConfig benchScene() {
  vcl::SceneConfig config;
  vcl::Box box;
  box.name = "box";
  box.pose.translation() = Eigen::Vector3d(0.05, 0.42, 0.02);
  box.size = Eigen::Vector3d(0.08, 0.08, 0.12);
  config.obstacles.push_back(box);
  return config;
}

void BM_StereoRenderWithDepthAndLabels(benchmark::State& state) {
  vcl::Simulator sim(benchScene());
  vcl::StereoFrame frame;
  frame.allocate(sim.rig().left.width, sim.rig().left.height);
  for (auto _ : state) {
    sim.render(frame);
    benchmark::DoNotOptimize(frame.left_rgb.data);
  }
  state.counters["stereo_fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StereoRenderWithDepthAndLabels)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CollisionCheckedCommand(benchmark::State& state) {
  // A 10 deg motion on both joints: 20 sub-steps of 0.5 deg, each a Bullet query.
  vcl::Simulator sim(benchScene());
  vcl::Command forth{vcl::Command::Mode::kRelative, {0.1745, 0.1745}};
  vcl::Command back{vcl::Command::Mode::kRelative, {-0.1745, -0.1745}};
  bool flip = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim.step((flip = !flip) ? forth : back));
  }
}
BENCHMARK(BM_CollisionCheckedCommand)->Unit(benchmark::kMillisecond);

void BM_SimulatorConstruction(benchmark::State& state) {
  for (auto _ : state) {
    vcl::Simulator sim(benchScene());
    benchmark::DoNotOptimize(sim.q());
  }
}
BENCHMARK(BM_SimulatorConstruction)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
