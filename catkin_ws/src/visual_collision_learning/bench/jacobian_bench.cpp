// Jacobian-grid figures for the notes: estimating the paper's whole 11 x 11 grid from its four test displacements
// per cell, 10^5 lookups, the damped inverse, a Broyden update and a save/load round trip. The synthetic image
// Jacobian is that of a planar 2-link arm's tip seen by a camera looking down its axis (f = 500 px, links 0.30 m and
// 0.25 m at 1 m), plus 0.5 px Gaussian noise. Run with `make bench`.
#include "visual_collision_learning/jacobian/broyden_update.h"
#include "visual_collision_learning/jacobian/cell_jacobian.h"
#include "visual_collision_learning/jacobian/damped_inverse.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/jacobian/jacobian_grid_io.h"
#include "visual_collision_learning/jacobian/test_displacements.h"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace jac = visual_collision_learning::jacobian;

namespace {

/// d(tip in px) / dq of the planar arm [px/rad].
Eigen::Matrix2d armJacobian(const Eigen::Vector2d& q) {
  const double f = 500.0, l1 = 0.30, l2 = 0.25;
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  Eigen::Matrix2d J;
  J << -l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12;
  return f * J;
}

/// The (dq, dx) samples of every cell: the paper's four displacements, a secant of the arm (not its tangent), noisy.
struct Samples {
  jac::JacobianGridSpec spec;
  std::vector<Eigen::Vector2d> dq = jac::defaultTestDisplacements();
  std::vector<std::vector<Eigen::Vector2d>> dx;  // per cell

  Samples() {
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 0.5);
    for (int i = 0; i < spec.n1; ++i) {
      for (int j = 0; j < spec.n2; ++j) {
        const Eigen::Vector2d q = spec.nodePosture(i, j);
        std::vector<Eigen::Vector2d> cell;
        for (const auto& d : dq) cell.push_back(armJacobian(q + 0.5 * d) * d + Eigen::Vector2d(noise(rng), noise(rng)));
        dx.push_back(cell);
      }
    }
  }
};

const Samples& samples() {
  static const Samples s;
  return s;
}

jac::JacobianGrid estimateGrid() {
  const Samples& s = samples();
  jac::JacobianGrid grid(s.spec);
  for (int i = 0; i < s.spec.n1; ++i) {
    for (int j = 0; j < s.spec.n2; ++j) {
      grid.setCell(i, j, jac::JacobianCell::fromEstimate(jac::estimateCellJacobian(s.dq, s.dx[s.spec.index(i, j)])));
    }
  }
  return grid;
}

void BM_EstimateWholeGrid(benchmark::State& state) {
  samples();
  for (auto _ : state) {
    jac::JacobianGrid grid = estimateGrid();
    benchmark::DoNotOptimize(grid.cells().data());
  }
  state.SetItemsProcessed(state.iterations() * samples().spec.cellCount());
  state.SetLabel("11x11 cells, l = 4 (items = cells)");
}
BENCHMARK(BM_EstimateWholeGrid)->Unit(benchmark::kMicrosecond);

void BM_EstimateOneCell(benchmark::State& state) {
  const Samples& s = samples();
  for (auto _ : state) {
    auto r = jac::estimateCellJacobian(s.dq, s.dx[60]);
    benchmark::DoNotOptimize(r.J.data());
  }
}
BENCHMARK(BM_EstimateOneCell);

void BM_Lookup100k(benchmark::State& state) {
  const jac::JacobianGrid grid = estimateGrid();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u1(grid.spec().q_min[0] - 0.05, grid.spec().q_max[0] + 0.05);
  std::uniform_real_distribution<double> u2(grid.spec().q_min[1] - 0.05, grid.spec().q_max[1] + 0.05);
  std::vector<Eigen::Vector2d> q(100000);
  for (auto& p : q) p = Eigen::Vector2d(u1(rng), u2(rng));
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& p : q) sum += grid.lookup(p).J(0, 0);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(q.size()));
  state.SetLabel("1e5 lookups per iteration, ~15% clamped");
}
BENCHMARK(BM_Lookup100k)->Unit(benchmark::kMicrosecond);

void BM_DampedInverse(benchmark::State& state) {
  const Eigen::Matrix2d J = armJacobian(Eigen::Vector2d(0.4, 1.7));
  double lambda = 1.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lambda);
    Eigen::Matrix2d inv = jac::dampedInverse(J, lambda);
    benchmark::DoNotOptimize(inv.data());
  }
}
BENCHMARK(BM_DampedInverse);

void BM_BroydenUpdate(benchmark::State& state) {
  Eigen::Matrix2d J = armJacobian(Eigen::Vector2d(0.4, 1.7));
  const Eigen::Vector2d dq(0.01, -0.02), dx(3.0, 1.0);
  for (auto _ : state) {
    J = jac::broydenUpdate(J, dq, dx, 0.1);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_BroydenUpdate);

void BM_SaveLoadRoundTrip(benchmark::State& state) {
  const jac::JacobianGrid grid = estimateGrid();
  const std::string path = "/tmp/jacobian_bench_" + std::to_string(static_cast<long>(::getpid())) + ".yaml";
  for (auto _ : state) {
    jac::saveJacobianGrid(grid, path);  // includes an fsync
    jac::JacobianGrid loaded = jac::loadJacobianGrid(path);
    benchmark::DoNotOptimize(loaded.cells().data());
  }
  std::remove(path.c_str());
}
BENCHMARK(BM_SaveLoadRoundTrip)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
