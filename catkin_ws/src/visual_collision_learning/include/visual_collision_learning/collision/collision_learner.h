#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "visual_collision_learning/collision/blocked_transition.h"
#include "visual_collision_learning/collision/collision_feature_memory.h"
#include "visual_collision_learning/collision/collision_recognizer.h"
#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/collision/consistent_recognizer.h"
#include "visual_collision_learning/collision/contact_geometry.h"
#include "visual_collision_learning/collision/emerged_features.h"
#include "visual_collision_learning/collision/scene_memory.h"
#include "visual_collision_learning/collision/model_switcher.h"
#include "visual_collision_learning/collision/observed_body_motion.h"
#include "visual_collision_learning/collision/paper_recognizer.h"
#include "visual_collision_learning/collision/recognizer_factory.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/vision/feature_matcher.h"
#include "visual_collision_learning/vision/feature_set.h"
#include "visual_collision_learning/vision/noise_feature_store.h"

namespace visual_collision_learning {
namespace collision {

/// How the learner measures the body's motion when the body detector found no moving cluster.
struct LocalMotionConfig {
  /// Matches whose before-keypoint lies within radius_px of x(t) [px] are used (observedBodyMotion), in (0, 1e4].
  double radius_px = 25.0;
  /// Fewer of them: no observation, in [1, 1e5].
  int min_matches = 3;
  /// Beyond the paper: when at least veto_min_matches of those matches moved as predicted, within
  /// veto_fraction * |J dq| of J dq, the arm moved and the median of all of them was pulled towards zero by the
  /// static background around x(t): the observation is then the median motion of those that moved
  /// (bodyMotionAsPredicted), so a free step is not taken for a blocked one. veto_min_matches in [0, 1e5]
  /// (0 disables the veto), veto_fraction in (0, 1].
  int veto_min_matches = 3;
  double veto_fraction = 0.3;

  /// Throws ConfigError naming the first field out of range ("collision.local_motion.<field>").
  void validate() const;
};

/// Everything the collision learner needs; defaults in config/experiment.yaml mirror these.
struct CollisionLearnerConfig {
  ModelSwitcherConfig switcher;
  BlockedTransitionConfig blocked;
  LocalMotionConfig local_motion;
  EmergedFilterConfig filter;
  CollisionMemoryConfig memory;
  PaperRecognizerConfig paper;
  ConsistentRecognizerConfig consistent;
  /// The geometric recogniser's: what it learns over a learning session, and how it recognises (both read from
  /// collision.geometric.*).
  ContactLearningConfig geometric_learning;
  GeometricRecognizerConfig geometric;
  /// The recognisers run on every after frame, in this order (names of makeCollisionRecognizer), at most one of
  /// each; may be empty.
  std::vector<std::string> recognizers{"paper", "consistent"};
  /// Matcher used when a StepInput carries no matches (vision::MatchParams; its fields as
  /// "collision.matching.<field>").
  vision::MatchParams matching;
  /// Memorise features on blocked steps; false for recognition-only runs (the memory is then never changed).
  bool learning = true;
  /// false (the paper's): what emerged in a step is what the after frame has and its before frame had not.
  /// true: a step in which the body did not move is compared with the before frame of the last step in which it
  /// did (with an arm that stops at the contact, the push that cannot move then learns what came with the
  /// move into contact). Measured both ways (see the README): true memorised ~20x more and raised false alarms.
  bool emerged_since_last_move = false;
  /// true: every step compares its frames for the emerged features (their count in collision_state, drawn on the
  /// debug image). false: only a step that memorises does (blocked, learning on), and one whose frames were matched
  /// anyway (given matches, or the body read from the matches because none was found). The comparison of two
  /// ~3000-keypoint frames (~10 ms) would otherwise sit on the closed loop's path: the planner waits for each
  /// step's collision_state before its next command.
  bool emerged_every_step = false;
  /// Beyond the paper ("emerge ... for the first time"): emerged features already seen at their place in a frame
  /// the arm left freely are dropped before memorising (SceneMemory).
  SceneMemoryConfig scene_memory;

  /// Throws ConfigError naming the first field out of range ("collision.<group>.<field>",
  /// e.g. "collision.switcher.sigma_px").
  void validate() const;
};

/// A body position that may be unknown.
struct BodyEstimate {
  bool known = false;
  Eigen::Vector2d position_px = Eigen::Vector2d::Zero();  ///< [px]; meaningful when known
};

/// One motor command's worth of observations.
struct StepInput {
  vision::FeatureSet before;  ///< features of the frame before the command
  vision::FeatureSet after;   ///< features of the frame after it
  /// Matches before -> after. When present, they are used as they are (e.g. the body detector's, so that every
  /// consumer sees the same); when absent the learner matches with config.matching.
  std::optional<vision::MatchResult> matches;
  /// x(t). When unknown the learner uses the position it tracks (bodyPosition()).
  BodyEstimate body_before;
  /// The body detector's observation of the after frame (found, position): x(t + dt) when found.
  BodyEstimate body_after;
  Eigen::Vector2d q_before = Eigen::Vector2d::Zero();      ///< joint reading before the command [rad]
  Eigen::Vector2d q_after = Eigen::Vector2d::Zero();       ///< joint reading after it [rad] (a check only)
  Eigen::Vector2d dq_commanded = Eigen::Vector2d::Zero();  ///< the command Delta q [rad]
  /// The after frame's depth with the left camera's intrinsics (the geometric recogniser's); null when none came.
  std::shared_ptr<const DepthImage> after_depth;
};

/// Where StepReport::observed_px came from.
enum class ObservationSource {
  kNone,          ///< no observation of x(t + dt): the switcher did not run
  kBodyDetector,  ///< StepInput::body_after
  kLocalMotion,   ///< x(t) + observedBodyMotion() around x(t)
  kVetoMotion,    ///< x(t) + bodyMotionAsPredicted() around x(t) (LocalMotionConfig::veto_min_matches)
};
/// "none", "body_detector", "local_motion", "veto_motion".
std::string toString(ObservationSource source);

/// What one step found: everything the collision_state message and a Figure-4 debug image carry.
struct StepReport {
  /// The switcher ran: x(t), x(t + dt) and a Jacobian were available. When false, reason says why.
  bool evaluated = false;
  std::string reason;  ///< why not evaluated, or notes; empty otherwise

  // Bodies [px].
  BodyEstimate body_before;  ///< x(t) used (the input's, else the tracked one)
  ObservationSource observation = ObservationSource::kNone;
  Eigen::Vector2d observed_px = Eigen::Vector2d::Zero();  ///< x(t + dt) used by the switcher
  BodyMotion local_motion;                                ///< observedBodyMotion() around x(t) (when computed)
  BodyEstimate body_tracked;                              ///< the tracked x after this step

  // Models.
  Eigen::Vector2d predicted_motion_px = Eigen::Vector2d::Zero();  ///< J(q) dq [px]
  Eigen::Vector2d observed_motion_px = Eigen::Vector2d::Zero();   ///< x(t + dt) - x(t) [px]
  SwitchResult switching;                ///< per-model predictions, errors, responsibilities, created
  std::vector<std::string> model_names;  ///< after this step, model order
  int responsible_model = -1;            ///< = switching.responsible
  std::string responsible_name;          ///< its name; empty when -1

  // Blocked, from vision alone.
  bool blocked = false;
  BodyMotion moved_as_predicted;  ///< bodyMotionAsPredicted() around x(t) (when computed: body not found)
  /// The joint readings beside it, never used for the decision: q_after - q_before [rad], and whether the joints
  /// moved less than half the command (what a blocked arm's encoders would say).
  Eigen::Vector2d measured_dq = Eigen::Vector2d::Zero();
  bool joints_blocked = false;

  // Features (indices into the after frame).
  /// After-keypoints unmatched in this step's before frame; with emerged_since_last_move, in the before frame of
  /// the last step in which the body moved when it did not move in this one.
  std::vector<int> emerged;
  /// The frames were compared, so emerged is meaningful: a memorising step, one whose frames were matched anyway,
  /// or emerged_every_step.
  bool emerged_counted = false;
  bool emerged_since_earlier_frame = false;  ///< emerged was taken against an earlier frame than this step's before
  EmergedFilterResult filtered;  ///< emerged split into kept / dropped (only computed on a learning step)
  std::vector<int> memorised;    ///< kept features actually added (not duplicates)
  bool learned = false;          ///< this step memorised (blocked, static model responsible, learning on)
  /// Why the geometric learner did not take this step's frame or contact ("" when it did, or was not asked).
  std::string geometry_note;
  std::size_t memory_size = 0;   ///< after this step

  /// The after frame as seen by every configured recogniser, in config order (body: body_tracked).
  std::vector<Recognition> recognitions;
  double processing_ms = 0.0;  ///< wall time of step() [ms]
};

/// The collision learner of paper §3.3 (ROS-free; the CollisionLearner nodelet wraps it).
///
/// Each step():
/// 1. matches before -> after when needed (given matches are used as they are; see emerged_every_step) and lists
///    the emerged features (unmatched after-keypoints) where they are counted;
/// 2. with x(t) known: predicted motion J(q_before) dq_commanded (Eq. 5); observed x(t + dt) = the body detector's
///    position when found, else x(t) + the median motion of the matches around x(t) (or of those that moved as
///    predicted, when enough did: LocalMotionConfig);
/// 3. blocked = isBlockedTransition(J dq, x(t + dt) - x(t)), from the image alone. The commanded dq is the
///    Delta q of Eq. 5; q_after - q_before is only reported beside it (a blocked arm's joints do not move, so using
///    it as Delta q would predict "no motion" and hide every contact);
/// 4. the ModelSwitcher, starting from {JacobianTransitionModel}, creating the StaticTransitionModel (Eq. 6) the
///    first time a blocked step is accounted for by no model (creation only on blocked steps);
/// 5. when blocked and a model other than 0 is responsible (and learning is on): the emerged features, filtered
///    (noise store, spatial gate, size), are memorised with q, dq and x(t);
/// 6. x is tracked: a blocked step keeps x(t); else x(t + dt) as observed in 2; else the found body's position
///    (when x(t) was unknown); else it becomes unknown;
/// 7. while learning, the after frame with its depth goes to the ContactGeometryLearner, and a step that learns
///    (blocked, a model other than 0 responsible: as 5, whether or not a feature was memorised) adds x(t) to the
///    contact locus; the geometry is learnt when learning is switched off (setLearning(false));
/// 8. every configured recogniser looks at the after frame with the tracked x as body position (and its depth).
class CollisionLearner {
 public:
  /// @param grid the Jacobian grid (§3.2); may have no valid cell yet (steps are then not evaluated)
  /// @param noise the noise-feature store of body acquisition; may be empty
  /// @throws ConfigError when config is out of range; std::invalid_argument when grid or noise is null.
  CollisionLearner(const CollisionLearnerConfig& config, std::shared_ptr<const jacobian::JacobianGrid> grid,
                   std::shared_ptr<const vision::NoiseFeatureStore> noise);

  /// Not copyable: the recognisers share its memory.
  CollisionLearner(const CollisionLearner&) = delete;
  CollisionLearner& operator=(const CollisionLearner&) = delete;

  /// One command. @throws std::invalid_argument when a frame is malformed, a match indexes outside its frame, or a
  /// q / dq / body position is not finite (the learner is left unchanged).
  StepReport step(const StepInput& input);

  /// Replaces the Jacobian model's grid (model 0). @throws std::invalid_argument when grid is null.
  void setJacobianGrid(std::shared_ptr<const jacobian::JacobianGrid> grid);
  /// Replaces the noise store. @throws std::invalid_argument when noise is null.
  void setNoiseStore(std::shared_ptr<const vision::NoiseFeatureStore> noise);

  /// The memorised collision features (shared with the recognisers).
  const CollisionFeatureMemory& memory() const { return *memory_; }
  /// Replaces the memory by the file's (CollisionFeatureMemory::load, with config.memory).
  /// @throws CollisionMemoryFileError as load(); the memory is unchanged then.
  void loadMemory(const std::string& path);
  /// @throws std::runtime_error as CollisionFeatureMemory::save().
  void saveMemory(const std::string& path) const { memory_->save(path); }

  /// Features seen on the body while it moved freely (the members of a found body cluster): the arm's own
  /// appearance, which filterEmerged() keeps out of the memory (EmergedFilterConfig::body_distance). Kept
  /// bounded: de-duplicated at 2 px and at most 20000, a seeded uniform sample.
  /// @throws std::invalid_argument when the frame is malformed or an index is out of range (nothing added).
  void addBodyFeatures(const vision::FeatureSet& after, const std::vector<int>& members);
  const vision::NoiseFeatureStore& bodyFeatures() const { return body_features_; }

  /// The switcher's and the recognisers' parameters of `config` (collision_learner/live) from the next step on; the
  /// models, the memory and everything else kept. @throws ConfigError naming a bad value (nothing changes then).
  void setLiveConfig(const CollisionLearnerConfig& config);

  /// Learning on (memorise on blocked steps) or off (recognition only: the memory is never changed). Switching it
  /// off ends the geometric learner's session: a session with enough frames and a contact replaces the contact
  /// geometry. Returns what the session gave ("" when none was running), e.g. for the console.
  std::string setLearning(bool enabled);

  /// The contact geometry the geometric recogniser reads (empty until a session ended or loadGeometry()).
  const ContactGeometry& geometry() const { return *geometry_; }
  /// Replaces it by the file's. @throws ContactGeometryFileError (the geometry is unchanged then).
  void loadGeometry(const std::string& path);
  /// @throws std::runtime_error as ContactGeometry::save().
  void saveGeometry(const std::string& path) const { geometry_->save(path); }

  /// The tracked body position x.
  const BodyEstimate& bodyPosition() const { return tracked_; }
  /// Forgets the tracked body position (e.g. after the arm was repositioned without observation).
  void resetBodyPosition() {
    tracked_ = BodyEstimate();
    last_moving_before_.reset();
  }
  /// The models so far (model 0: Jacobian, model 1 once created: static).
  const ModelSwitcher& switcher() const { return switcher_; }
  /// The validated configuration.
  const CollisionLearnerConfig& config() const { return config_; }

 private:
  CollisionLearnerConfig config_;
  std::shared_ptr<const jacobian::JacobianGrid> grid_;
  std::shared_ptr<const vision::NoiseFeatureStore> noise_;
  std::shared_ptr<CollisionFeatureMemory> memory_;
  std::shared_ptr<ContactGeometry> geometry_;  ///< shared with the geometric recogniser
  ContactGeometryLearner contact_learner_;
  vision::FeatureMatcher matcher_;
  ModelSwitcher switcher_;
  std::vector<std::unique_ptr<CollisionRecognizer>> recognizers_;
  BodyEstimate tracked_;
  /// The before frame of the last transition in which the body moved: a push that cannot move at all shows the
  /// same image as the one before it, so what emerged "in this new transition" is seen against this frame.
  std::optional<vision::FeatureSet> last_moving_before_;
  vision::NoiseFeatureStore body_features_;
  SceneMemory scene_;  ///< what was seen where in the frames the arm left freely
};

}  // namespace collision
}  // namespace visual_collision_learning
