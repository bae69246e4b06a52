#include "visual_collision_learning/arm_interface/motion_monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace visual_collision_learning {
namespace arm_interface {

std::string secondsText(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f s", seconds);
  return text;
}

void ArmInterfaceConfig::validate() const {
  if (joint_names.empty()) throw ConfigError("joint_names", "must name the arm's joints, in command order");
  std::set<std::string> seen;
  for (const std::string& name : joint_names) {
    if (name.empty()) throw ConfigError("joint_names", "must not hold an empty name");
    if (!seen.insert(name).second) throw ConfigError("joint_names", "names '" + name + "' twice");
  }
  const std::size_t n = joint_names.size();
  if (q_min.size() != n) throw ConfigError("q_min", mustBe(std::to_string(n) + " values (one per joint)", q_min.size()));
  if (q_max.size() != n) throw ConfigError("q_max", mustBe(std::to_string(n) + " values (one per joint)", q_max.size()));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(q_min[i]) || !std::isfinite(q_max[i]) || !(q_min[i] < q_max[i])) {
      throw ConfigError("q_min", "must be finite and below q_max, got [" + std::to_string(q_min[i]) + ", " +
                                     std::to_string(q_max[i]) + "] rad for " + joint_names[i]);
    }
  }
  if (!(position_tolerance > 0 && position_tolerance < 0.5)) throw ConfigError("position_tolerance", mustBe("in (0, 0.5) rad", position_tolerance));
  if (!(still_threshold > 0 && still_threshold < 0.5)) throw ConfigError("still_threshold", mustBe("in (0, 0.5) rad", still_threshold));
  if (!(settle_time > 0 && settle_time < 60)) throw ConfigError("settle_time", mustBe("in (0, 60) s", settle_time));
  if (!(timeout > settle_time && timeout < 600)) {
    throw ConfigError("timeout", mustBe("above settle_time (" + secondsText(settle_time) + ") and below 600 s", timeout));
  }
  if (!(frame_timeout > 0 && frame_timeout < 60)) throw ConfigError("frame_timeout", mustBe("in (0, 60) s", frame_timeout));
}

std::string jointText(const std::vector<std::string>& names, const std::vector<double>& q) {
  std::string text;
  for (std::size_t i = 0; i < q.size(); ++i) {
    char value[64];
    std::snprintf(value, sizeof(value), "%s%s %.4f", i ? ", " : "", i < names.size() ? names[i].c_str() : "?", q[i]);
    text += value;
  }
  return text;
}

std::optional<std::vector<double>> orderJoints(const std::vector<std::string>& names,
                                               const std::vector<double>& positions,
                                               const std::vector<std::string>& joint_names, std::string& error) {
  if (names.size() != positions.size()) {
    error = std::to_string(names.size()) + " names but " + std::to_string(positions.size()) + " positions";
    return std::nullopt;
  }
  std::vector<double> q;
  for (const std::string& joint : joint_names) {
    const auto it = std::find(names.begin(), names.end(), joint);
    if (it == names.end()) {
      error = "no joint '" + joint + "' (joint_names)";
      return std::nullopt;
    }
    const double value = positions[static_cast<std::size_t>(it - names.begin())];
    if (!std::isfinite(value)) {
      error = "joint '" + joint + "' reads " + std::to_string(value);
      return std::nullopt;
    }
    q.push_back(value);
  }
  return q;
}

MotionMonitor::MotionMonitor(ArmInterfaceConfig config) : config_(std::move(config)) {}

MotionMonitor::Start MotionMonitor::begin(const ArmCommand& command, const std::vector<double>& q_now,
                                          std::int64_t stamp_ns, double now) {
  const std::size_t n = config_.joint_names.size();
  Start start;
  StepAnswer& a = start.refusal;
  a.id = command.id;
  a.q_before = a.q_after = q_now;
  a.dq_commanded.assign(n, 0.0);
  a.settle_stamp_ns = stamp_ns;
  if (command.mode != ArmCommand::kRelative && command.mode != ArmCommand::kAbsolute) {
    a.reason = "unknown mode " + std::to_string(command.mode) + " (0 RELATIVE, 1 ABSOLUTE)";
    return start;
  }
  if (command.q.size() != n) {
    a.reason = "expected " + std::to_string(n) + " joint values, got " + std::to_string(command.q.size());
    return start;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(command.q[i])) {
      a.reason = "q[" + std::to_string(i) + "] is not finite";
      return start;
    }
  }
  std::vector<double> requested(n), target(n);
  for (std::size_t i = 0; i < n; ++i) {
    requested[i] = command.mode == ArmCommand::kRelative ? q_now[i] + command.q[i] : command.q[i];
    target[i] = std::min(std::max(requested[i], config_.q_min[i]), config_.q_max[i]);
    a.dq_commanded[i] = target[i] - q_now[i];
    if (std::abs(target[i] - requested[i]) > 1e-12) a.clamped = true;
  }
  a.accepted = true;
  if (a.clamped) {
    a.reason = "target " + jointText(config_.joint_names, requested) + " rad clamped to the joint limits: " +
               jointText(config_.joint_names, target);
  }
  answer_ = a;
  start.accepted = true;
  start.target = target_ = target;
  start.refusal = StepAnswer();
  last_q_ = still_q_ = q_now;
  last_stamp_ns_ = stamp_ns;
  began_ = still_since_ = now;
  active_ = true;
  return start;
}

double MotionMonitor::distanceToTarget(const std::vector<double>& q, std::size_t* worst) const {
  double d = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (std::abs(q[i] - target_[i]) > d) {
      d = std::abs(q[i] - target_[i]);
      if (worst) *worst = i;
    }
  }
  return d;
}

std::optional<StepAnswer> MotionMonitor::update(const std::vector<double>& q, std::int64_t stamp_ns, double now) {
  if (!active_ || q.size() != target_.size()) return std::nullopt;
  last_q_ = q;
  last_stamp_ns_ = stamp_ns;
  if (distanceToTarget(q, nullptr) <= config_.position_tolerance) return finish("");
  double moved = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) moved = std::max(moved, std::abs(q[i] - still_q_[i]));
  if (moved > config_.still_threshold) {
    still_q_ = q;
    still_since_ = now;
    return std::nullopt;
  }
  if (now - still_since_ < config_.settle_time) return std::nullopt;
  return finish("stopped short of the target (still for " + secondsText(config_.settle_time) + ")");
}

std::optional<StepAnswer> MotionMonitor::expire(double now) {
  if (!active_ || now - began_ < config_.timeout) return std::nullopt;
  return finish("timed out after " + secondsText(config_.timeout));
}

StepAnswer MotionMonitor::finish(const std::string& outcome) {
  active_ = false;
  StepAnswer a = std::move(answer_);
  a.q_after = last_q_;
  a.settle_stamp_ns = last_stamp_ns_;
  if (!outcome.empty()) {
    std::size_t worst = 0;
    char remaining[160];
    const double d = distanceToTarget(last_q_, &worst);
    std::snprintf(remaining, sizeof(remaining), ": %s %.4f rad from it", config_.joint_names[worst].c_str(), d);
    a.reason += (a.reason.empty() ? "" : "; ") + outcome + remaining;
  }
  return a;
}

}  // namespace arm_interface
}  // namespace visual_collision_learning
