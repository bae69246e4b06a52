#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/collision/state_transition_model.h"

namespace visual_collision_learning {
namespace collision {

/// Parameters of ModelSwitcher.
struct ModelSwitcherConfig {
  /// Scale of the prediction error in the responsibilities, sigma [px], in (0, 1e4].
  double sigma_px = 3.0;
  /// A model accounts for a transition when its prediction error is <= this [px], in (0, 1e4]. When none does,
  /// the switcher asks its factory for a new model.
  double account_threshold_px = 6.0;
  /// No model is created beyond this many, in [1, 100]. 2 is the paper's setting: Eq. 5 and Eq. 6.
  int max_models = 2;

  /// Throws ConfigError naming the first field out of range ("collision.switcher.<field>").
  void validate() const;
};

/// What ModelSwitcher::evaluate() found for one transition; vectors have one element per model, in model order
/// (after a creation, the new model included).
struct SwitchResult {
  /// x_hat_i(t + dt) [px]; NaN for a model that could not predict.
  std::vector<Eigen::Vector2d> predictions;
  /// e_i = |x_hat_i - x_obs| [px]; +inf for a model that could not predict.
  std::vector<double> errors;
  /// lambda_i in [0, 1], summing to 1 over the models that predicted (0 for the others); all 0 when none did.
  std::vector<double> responsibilities;
  /// Why model i could not predict; empty when it did.
  std::vector<std::string> unavailable;
  /// argmax_i lambda_i (the lowest index on ties); -1 when no model could predict.
  int responsible = -1;
  /// A new model was created for this transition (it is the last one).
  bool created = false;
  /// The smallest error is <= account_threshold_px (after any creation).
  bool accounted = false;
  /// Notes: why no model was created although none accounted, or why nothing could be evaluated.
  std::string reason;
};

/// The switcher of the MOSAIC scheme (paper §3.3, Figure 5) over a list of state-transition models.
///
/// For a transition with observed position x_obs = x(t + dt), every model predicts x_hat_i and
/// \f[ e_i = \| \hat{\bf x}_i - {\bf x}_{obs} \|, \qquad
///     \lambda_i = \frac{\exp(-e_i^2 / 2\sigma^2)}{\sum_j \exp(-e_j^2 / 2\sigma^2)} \f]
/// computed with the largest exponent subtracted first, so that no term underflows to 0/0. When the smallest
/// error exceeds account_threshold_px, no model accounts for the transition: the factory is asked for a new one
/// (if creation is allowed and fewer than max_models exist), which is appended and evaluated with the others.
/// In the paper's setting the list starts as {JacobianTransitionModel} and the factory makes the
/// StaticTransitionModel, so the first blocked command creates model 1 and later ones select it.
class ModelSwitcher {
 public:
  /// Makes a model for a transition that no existing model accounts for; may return null to decline.
  /// Arguments: the transition and the observed position x(t + dt) [px].
  using ModelFactory =
      std::function<std::unique_ptr<StateTransitionModel>(const Transition&, const Eigen::Vector2d& observed_px)>;

  /// @param models the initial models (model 0 first), at least one, none null
  /// @param factory called when no model accounts for a transition; may be empty (then nothing is ever created)
  /// @throws ConfigError when config is out of range; std::invalid_argument when models is empty, holds a null,
  ///         or holds more than config.max_models.
  ModelSwitcher(std::vector<std::unique_ptr<StateTransitionModel>> models, ModelFactory factory,
                const ModelSwitcherConfig& config = ModelSwitcherConfig());

  /// Evaluates every model on the transition against observed_px [px], creating a model as described above when
  /// allow_create is true.
  /// @throws std::invalid_argument when the transition or observed_px is not finite. A model's
  ///         PredictionUnavailable is caught and reported in SwitchResult::unavailable.
  SwitchResult evaluate(const Transition& transition, const Eigen::Vector2d& observed_px, bool allow_create = true);

  /// Models so far (>= 1).
  std::size_t modelCount() const { return models_.size(); }
  /// @throws std::out_of_range when i >= modelCount().
  const StateTransitionModel& model(std::size_t i) const;
  /// The models' names in order.
  std::vector<std::string> modelNames() const;
  /// Replaces model i (e.g. model 0 when a new Jacobian grid arrives).
  /// @throws std::out_of_range when i >= modelCount(); std::invalid_argument when model is null.
  void replaceModel(std::size_t i, std::unique_ptr<StateTransitionModel> model);

  /// The validated configuration.
  const ModelSwitcherConfig& config() const { return config_; }
  /// Another sigma or threshold from the next transition on, the models kept. @throws ConfigError out of range, or
  /// for fewer max_models than models made (nothing changes then).
  void setConfig(const ModelSwitcherConfig& config);

 private:
  void evaluateAll(const Transition& transition, const Eigen::Vector2d& observed_px, SwitchResult& result) const;

  std::vector<std::unique_ptr<StateTransitionModel>> models_;
  ModelFactory factory_;
  ModelSwitcherConfig config_;
};

}  // namespace collision
}  // namespace visual_collision_learning
