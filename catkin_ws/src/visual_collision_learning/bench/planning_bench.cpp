// Value-iteration figures (issue 10): GridPlanner::solve() on square grids of 10 x 10 to 1024 x 1024 cells, the
// target in the top-left corner (the farthest cell is then 2 (side - 1) steps away, the most for a square), beside a
// plain breadth-first search on the same free grid from the same target: the lower bound, since value iteration
// has to find the same distances and then confirm them. Plus 320 x 320 cut by three walls into a serpentine, to
// show the sweep order still converges in two sweeps when the paths wind. Run with `make bench`, e.g.
// `--benchmark_counters_tabular=true`.
#include "visual_collision_learning/planning/grid_planner.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace planning = visual_collision_learning::planning;
using planning::Action;

namespace {

planning::ImageGrid square(int side) {
  planning::ImageGrid g;
  g.x_min = g.y_min = 0;
  g.x_max = g.y_max = side;  // 1 px cells
  g.m1 = g.m2 = side;
  return g;
}

/// Breadth-first steps from `target` over the free 4-connected side x side grid into `dist` (queue: scratch, sized
/// by the caller so that the timing holds no allocation). @return the largest distance.
int breadthFirst(int side, int target, std::vector<int>& dist, std::vector<int>& queue) {
  std::fill(dist.begin(), dist.end(), -1);
  queue.clear();
  queue.push_back(target);
  dist[static_cast<std::size_t>(target)] = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    const int x = c % side, y = c / side, d = dist[static_cast<std::size_t>(c)] + 1;
    const auto visit = [&](int n) {
      if (dist[static_cast<std::size_t>(n)] >= 0) return;
      dist[static_cast<std::size_t>(n)] = d;
      queue.push_back(n);
    };
    if (y > 0) visit(c - side);
    if (y + 1 < side) visit(c + side);
    if (x > 0) visit(c - 1);
    if (x + 1 < side) visit(c + 1);
  }
  return dist[static_cast<std::size_t>(queue.back())];
}

void solveAndCount(benchmark::State& state, planning::GridPlanner& p, int farthest_steps) {
  int sweeps = 0;
  for (auto _ : state) {
    sweeps = p.solve();
    benchmark::ClobberMemory();
  }
  const double gamma = p.config().gamma;
  const double expected = -(1.0 - std::pow(gamma, farthest_steps)) / (1.0 - gamma);
  const int last = p.grid().cellCount() - 1;
  if (std::abs(p.value(last) - expected) > 1e-9) state.SkipWithError("wrong value at the far corner");
  state.counters["cells"] = p.grid().cellCount();
  state.counters["sweeps"] = sweeps;
}

void BM_ValueIteration(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  planning::GridPlanner p(square(side));
  p.setTarget(0);
  solveAndCount(state, p, 2 * (side - 1));
}
BENCHMARK(BM_ValueIteration)->Arg(10)->Arg(32)->Arg(100)->Arg(320)->Arg(1024)->Unit(benchmark::kMicrosecond);

void BM_BreadthFirst(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const auto n = static_cast<std::size_t>(side) * static_cast<std::size_t>(side);
  std::vector<int> dist(n), queue;
  queue.reserve(n);
  for (auto _ : state) benchmark::DoNotOptimize(breadthFirst(side, 0, dist, queue));
  if (dist.back() != 2 * (side - 1)) state.SkipWithError("wrong distance to the far corner");
  state.counters["cells"] = static_cast<double>(n);
}
BENCHMARK(BM_BreadthFirst)->Arg(10)->Arg(32)->Arg(100)->Arg(320)->Arg(1024)->Unit(benchmark::kMicrosecond);

/// Walls at x = side/4, side/2 and 3 side/4, blocked both ways, with a one-cell gap at the bottom, the top and the
/// bottom again: from the far corner to the top-left target the path runs the height of the grid three times.
void BM_ValueIterationWalls(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const planning::ImageGrid g = square(side);
  planning::GridPlanner p(g);
  p.setTarget(0);
  const int walls[] = {side / 4, side / 2, 3 * side / 4};
  for (int w = 0; w < 3; ++w) {
    const int gap = w % 2 == 0 ? side - 1 : 0;
    for (int y = 0; y < side; ++y) {
      if (y == gap) continue;
      p.block(g.index(walls[w] - 1, y), Action::kRight);
      p.block(g.index(walls[w], y), Action::kLeft);
    }
  }
  // side - 1 steps across in x and three full runs along y: down to the first gap, up to the second, down to the third.
  solveAndCount(state, p, 4 * (side - 1));
  state.counters["blocked"] = static_cast<double>(p.blockedCount());
}
BENCHMARK(BM_ValueIterationWalls)->Arg(320)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
