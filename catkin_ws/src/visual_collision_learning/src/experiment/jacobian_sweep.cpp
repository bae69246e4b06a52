#include "visual_collision_learning/experiment/jacobian_sweep.h"

#include "visual_collision_learning/jacobian/test_displacements.h"

#include <cmath>
#include <optional>

namespace visual_collision_learning {
namespace experiment {

namespace {

struct Edge {
  int to = 0;                                    // node index
  Eigen::Vector2d dq = Eigen::Vector2d::Zero();  // the test; unused for a jump
  bool jump = false;                             // a move without a test, added to balance the tour
};

/// The node that `q` lands on, if any (within a millionth of the spacing).
std::optional<int> nodeAt(const jacobian::JacobianGridSpec& grid, const Eigen::Vector2d& q) {
  const Eigen::Vector2d f = (q - grid.q_min).cwiseQuotient(grid.step());
  const double i = std::round(f[0]), j = std::round(f[1]);
  if (std::abs(f[0] - i) > 1e-6 || std::abs(f[1] - j) > 1e-6) return std::nullopt;
  if (i < 0 || j < 0 || i >= grid.n1 || j >= grid.n2) return std::nullopt;
  return grid.index(static_cast<int>(i), static_cast<int>(j));
}

}  // namespace

std::vector<SweepMove> makeJacobianSweep(const jacobian::JacobianGridSpec& grid, const Eigen::Vector2d& dq,
                                         bool chained) {
  const int n = grid.cellCount();
  auto posture = [&](int v) { return grid.nodePosture(v / grid.n2, v % grid.n2); };
  auto move = [&](int v) { return SweepMove{posture(v), ArmPort::Mode::kAbsolute, false, v / grid.n2, v % grid.n2}; };
  auto test = [&](int v, const Eigen::Vector2d& d) { return SweepMove{d, ArmPort::Mode::kRelative, true, v / grid.n2, v % grid.n2}; };
  std::vector<SweepMove> moves;
  if (!chained) {
    for (int v = 0; v < n; ++v) {
      for (const Eigen::Vector2d& d : jacobian::nodeTestDisplacements(grid, v / grid.n2, v % grid.n2, dq[0], dq[1])) {
        moves.push_back(move(v));
        moves.push_back(test(v, d));
      }
    }
    return moves;
  }

  std::vector<std::vector<Edge>> out(n);
  std::vector<std::vector<Eigen::Vector2d>> excursions(n);
  std::vector<int> balance(n, 0);  // out - in
  for (int v = 0; v < n; ++v) {
    for (const Eigen::Vector2d& d : jacobian::nodeTestDisplacements(grid, v / grid.n2, v % grid.n2, dq[0], dq[1])) {
      if (const std::optional<int> to = nodeAt(grid, posture(v) + d)) {
        out[v].push_back({*to, d, false});
        ++balance[v];
        --balance[*to];
      } else {
        excursions[v].push_back(d);
      }
    }
  }
  // Jumps from the nodes the tests enter more often than they leave to those they leave more often: then every
  // node is left as often as entered, and each connected part of the tour is one circuit.
  for (int from = 0, to = 0; from < n; ++from) {
    while (balance[from] < 0) {
      while (balance[to] <= 0) ++to;  // the sums of balance are 0: a surplus is left while a deficit is
      out[from].push_back({to, Eigen::Vector2d::Zero(), true});
      ++balance[from];
      --balance[to];
    }
  }

  std::vector<bool> visited(n, false);
  std::vector<std::size_t> next(n, 0);  // the first edge of each node not yet in a circuit
  auto arrive = [&](int v) {  // a node's excursions on its first visit
    if (visited[v]) return;
    visited[v] = true;
    for (const Eigen::Vector2d& d : excursions[v]) {
      moves.push_back(test(v, d));
      moves.push_back(move(v));
    }
  };
  for (int start = 0; start < n; ++start) {
    if (next[start] == out[start].size()) {
      if (!visited[start] && !excursions[start].empty()) {
        moves.push_back(move(start));
        arrive(start);
      }
      continue;
    }
    // Hierholzer: follow unused edges; a node left with none closes a sub-circuit, spliced in where it started.
    std::vector<int> stack{start};
    std::vector<const Edge*> via{nullptr};  // the edge that reached each stack entry
    std::vector<std::pair<int, const Edge*>> circuit;  // reversed
    while (!stack.empty()) {
      const int v = stack.back();
      if (next[v] < out[v].size()) {
        const Edge& e = out[v][next[v]++];
        stack.push_back(e.to);
        via.push_back(&e);
      } else {
        circuit.emplace_back(v, via.back());
        stack.pop_back();
        via.pop_back();
      }
    }
    moves.push_back(move(start));
    arrive(start);
    for (auto it = circuit.rbegin() + 1; it != circuit.rend(); ++it) {
      const int from = (it - 1)->first;
      const Edge& e = *it->second;
      if (e.jump) {
        moves.push_back(move(e.to));
      } else {  // the test, as an absolute move onto the node it ends on
        moves.push_back(SweepMove{posture(e.to), ArmPort::Mode::kAbsolute, true, from / grid.n2, from % grid.n2});
      }
      arrive(e.to);
    }
  }
  // A move that the next command replaces by another move (after a node's last excursion) is not sent.
  std::vector<SweepMove> sent;
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const bool replaced = k + 1 == moves.size() || (!moves[k + 1].test && moves[k + 1].mode == ArmPort::Mode::kAbsolute);
    if (moves[k].test || !replaced) sent.push_back(moves[k]);
  }
  return sent;
}

}  // namespace experiment
}  // namespace visual_collision_learning
