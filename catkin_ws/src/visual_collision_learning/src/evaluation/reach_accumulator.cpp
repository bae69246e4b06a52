#include "visual_collision_learning/evaluation/reach_accumulator.h"

#include "visual_collision_learning/evaluation/error_statistics.h"

#include <cmath>
#include <iterator>
#include <utility>

namespace visual_collision_learning {
namespace evaluation {

namespace {

bool covers(const ReachGoalInput& goal, std::uint32_t id) {
  return goal.first_command != 0 && goal.first_command <= id && id <= goal.last_command;
}

/// steps / shortest_steps of a goal that reached its target; NaN otherwise (a failed goal's steps are no path to
/// the target, and shortest_steps 0 means the planner did not know it).
double pathRatio(const ReachGoalInput& goal) {
  if (!goal.success || goal.shortest_steps == 0) return std::nan("");
  return static_cast<double>(goal.steps) / goal.shortest_steps;
}

double mean(double sum, int count) { return count > 0 ? sum / count : std::nan(""); }

Json point(const Eigen::Vector2d& p) {
  Json j = Json::array();
  j.push_back(p.x());
  j.push_back(p.y());
  return j;
}

}  // namespace

void ReachAccumulator::addStepTruth(std::uint32_t id, bool hit_obstacle) {
  if (!hit_obstacle) {
    hits_.erase(id);
    return;
  }
  hits_.insert(id);
  if (hits_.size() <= kHitCapacity) return;
  // Credit the oldest hit to the goals that already hold it, so that their contacts stay what they were.
  const std::uint32_t oldest = *hits_.begin();
  hits_.erase(hits_.begin());
  for (auto& phase : phases_) {
    for (Goal& goal : phase.second) goal.forgotten_contacts += covers(goal.input, oldest);
  }
}

void ReachAccumulator::addGoal(const ReachGoalInput& goal) {
  if (goal.phase != kReachingPhase && goal.phase != kAvoidancePhase) return;
  phases_[goal.phase].push_back({goal, 0});
}

int ReachAccumulator::contacts(const ReachGoalInput& goal) const {
  if (goal.first_command == 0 || goal.last_command < goal.first_command) return 0;
  const auto from = hits_.lower_bound(goal.first_command);
  const auto to = hits_.upper_bound(goal.last_command);
  return static_cast<int>(std::distance(from, to));
}

Json ReachAccumulator::block(const std::string& phase) const {
  Json j = Json::object();
  const auto it = phases_.find(phase);
  if (it == phases_.end()) return j;
  const std::vector<Goal>& goals = it->second;
  const Goal& demo = goals.front();

  int trials = 0, successes = 0, contacts = 0, without_contact = 0, ratios = 0;
  double steps_sum = 0, ratio_sum = 0;
  std::map<std::string, int> failures;
  for (std::size_t k = 1; k < goals.size(); ++k) {
    const ReachGoalInput& g = goals[k].input;
    const int c = contactsOf(goals[k]);
    ++trials;
    contacts += c;
    without_contact += c == 0;
    if (!g.success) {
      ++failures[g.reason.empty() ? kNoReason : g.reason];
      continue;
    }
    ++successes;
    steps_sum += g.steps;
    const double ratio = pathRatio(g);
    if (std::isfinite(ratio)) {
      ratio_sum += ratio;
      ++ratios;
    }
  }

  j["trials"] = trials;
  j["successes"] = successes;
  j["success_rate"] = rate(successes, trials);
  if (phase == kAvoidancePhase) {
    j["contacts"] = contacts;
    j["mean_contacts"] = rate(contacts, trials);
    j["trials_without_contact"] = without_contact;
  }
  j["mean_steps"] = mean(steps_sum, successes);
  j["mean_path_ratio"] = mean(ratio_sum, ratios);

  Json d = Json::object();
  d["success"] = demo.input.success;
  d["steps"] = static_cast<double>(demo.input.steps);
  d["shortest_steps"] = static_cast<double>(demo.input.shortest_steps);
  d["path_ratio"] = pathRatio(demo.input);
  d["contacts"] = contactsOf(demo);
  d["blocked"] = static_cast<double>(demo.input.blocked);
  d["reason"] = demo.input.reason;
  j["demo"] = std::move(d);

  Json f = Json::object();
  for (const auto& kv : failures) f[kv.first] = kv.second;
  j["failures"] = std::move(f);

  Json list = Json::array();
  for (std::size_t k = 0; k < goals.size(); ++k) {
    const ReachGoalInput& g = goals[k].input;
    Json e = Json::object();
    e["demo"] = k == 0;
    e["target_px"] = point(g.target_px);
    Json path = Json::array();
    for (const Eigen::Vector2d& p : g.path) path.push_back(point(p));
    e["path_px"] = std::move(path);
    e["success"] = g.success;
    e["steps"] = static_cast<double>(g.steps);
    e["shortest_steps"] = static_cast<double>(g.shortest_steps);
    e["blocked"] = static_cast<double>(g.blocked);
    e["contacts"] = contactsOf(goals[k]);
    e["reason"] = g.reason;
    list.push_back(std::move(e));
  }
  j["goals"] = std::move(list);
  return j;
}

}  // namespace evaluation
}  // namespace visual_collision_learning
