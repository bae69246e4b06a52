#pragma once

#include "visual_collision_learning/vision/command_frame_pairer.h"

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <vector>

namespace visual_collision_learning {
namespace collision {

/// The observation of a command's body (the tracked point or the motion cluster), as the learner needs it.
struct BodyReading {
  std::uint32_t id = 0;
  bool found = false;
  Eigen::Vector2d position_px = Eigen::Vector2d::Zero();  ///< after the command
  /// Where the same observation puts the body before the command (its position less its displacement), when
  /// found: x(t) of the one part it saw, not whatever part the previous observation saw.
  std::optional<Eigen::Vector2d> before_px;
  std::vector<int> members;  ///< the body cluster's keypoints, indices into the after frame
};

/// Puts together what the collision learner needs for each command: the frames before and after it (paired
/// by vision::CommandFramePairer) and, for a probe (a command small enough to be one), the body detector's
/// observation of it. Everything may arrive in any order. A probe waits for its body; when `max_waiting`
/// later commands are complete before it, it goes on without one (a lost observation never stalls the
/// learner). Commands come out in the pairer's order (stamp order).
template <typename Frame>
class StepAssembler {
 public:
  using Pairer = vision::CommandFramePairer<Frame>;
  struct Item {
    typename Pairer::Pair pair;
    bool probe = false;
    std::optional<BodyReading> body;  ///< the probe's body observation, if it came
    /// The motion cluster's observation of the command, if it came before the command was ready (never waited for),
    /// when the learner follows another body: its members are the arm's appearance wherever it moved most.
    std::optional<BodyReading> cluster;
  };

  /// @param max_probe_step a command whose largest joint displacement exceeds this [rad] is not a probe
  StepAssembler(std::int64_t stamp_tolerance_ns, double joint_tolerance, double max_probe_step, std::size_t max_waiting = 4)
      : pairer_(stamp_tolerance_ns, joint_tolerance), max_probe_step_(max_probe_step), max_waiting_(max_waiting) {}

  void addFrame(std::int64_t stamp_ns, typename Pairer::FramePtr frame) {
    pairer_.addFrame(stamp_ns, std::move(frame));
    collect();
  }
  void addStep(const vision::StepInfo& step) {
    pairer_.addStep(step);
    collect();
  }
  /// Lets a step waiting for the one before it go once its wait is over (vision::CommandFramePairer::poll).
  void poll() {
    pairer_.poll();
    collect();
  }
  std::size_t pendingSteps() const { return pairer_.pendingSteps(); }
  void addBody(const BodyReading& body) {
    bodies_[body.id] = body;
    while (bodies_.size() > 64) bodies_.erase(bodies_.begin());
    collect();
  }
  /// The motion cluster's observation, kept beside the body the learner follows (Item::cluster).
  void addClusterBody(const BodyReading& body) {
    clusters_[body.id] = body;
    while (clusters_.size() > 64) clusters_.erase(clusters_.begin());
  }
  /// Steps that could not be paired (see vision::CommandFramePairer::takeDropped).
  std::vector<typename Pairer::Dropped> takeDropped() { return pairer_.takeDropped(); }

  /// The commands ready to process, in order.
  std::vector<Item> takeReady() {
    std::vector<Item> out;
    while (!waiting_.empty()) {
      Item& front = waiting_.front();
      auto b = bodies_.find(front.pair.step.id);
      if (b != bodies_.end()) {
        front.body = b->second;
        bodies_.erase(b);
      }
      if (front.probe && !front.body && waiting_.size() <= max_waiting_) break;
      auto c = clusters_.find(front.pair.step.id);
      if (c != clusters_.end()) {
        front.cluster = c->second;
        clusters_.erase(c);
      }
      out.push_back(std::move(front));
      waiting_.pop_front();
    }
    return out;
  }

 private:
  void collect() {
    for (auto& pair : pairer_.takePairs()) {
      Item item;
      item.probe = pair.step.dq_commanded.cwiseAbs().maxCoeff() <= max_probe_step_;
      item.pair = std::move(pair);
      waiting_.push_back(std::move(item));
    }
  }

  Pairer pairer_;
  double max_probe_step_;
  std::size_t max_waiting_;
  std::deque<Item> waiting_;
  std::map<std::uint32_t, BodyReading> bodies_, clusters_;
};

}  // namespace collision
}  // namespace visual_collision_learning
