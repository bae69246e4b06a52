#include "visual_collision_learning/collision/model_switcher.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "visual_collision_learning/collision/config_error.h"

namespace visual_collision_learning {
namespace collision {

void ModelSwitcherConfig::validate() const {
  if (!(sigma_px > 0.0 && sigma_px <= 1e4))
    throw ConfigError("collision.switcher.sigma_px", mustBe("in (0, 1e4]", sigma_px));
  if (!(account_threshold_px > 0.0 && account_threshold_px <= 1e4)) {
    throw ConfigError("collision.switcher.account_threshold_px", mustBe("in (0, 1e4]", account_threshold_px));
  }
  if (max_models < 1 || max_models > 100) {
    throw ConfigError("collision.switcher.max_models", mustBe("in [1, 100]", max_models));
  }
}

void ModelSwitcher::setConfig(const ModelSwitcherConfig& config) {
  config.validate();
  if (models_.size() > static_cast<std::size_t>(config.max_models)) {
    throw ConfigError("collision.switcher.max_models", mustBe(">= the " + std::to_string(models_.size()) +
                                                              " models made", config.max_models));
  }
  config_ = config;
}

ModelSwitcher::ModelSwitcher(std::vector<std::unique_ptr<StateTransitionModel>> models, ModelFactory factory,
                             const ModelSwitcherConfig& config)
    : models_(std::move(models)), factory_(std::move(factory)), config_(config) {
  config_.validate();
  if (models_.empty()) throw std::invalid_argument("ModelSwitcher: needs at least one model (model 0)");
  for (std::size_t i = 0; i < models_.size(); ++i) {
    if (!models_[i]) throw std::invalid_argument("ModelSwitcher: model " + std::to_string(i) + " is null");
  }
  if (models_.size() > static_cast<std::size_t>(config_.max_models)) {
    throw std::invalid_argument(
        "ModelSwitcher: " + std::to_string(models_.size()) +
        " initial models, more than collision.switcher.max_models = " + std::to_string(config_.max_models));
  }
}

const StateTransitionModel& ModelSwitcher::model(std::size_t i) const {
  if (i >= models_.size()) {
    throw std::out_of_range("ModelSwitcher::model: " + std::to_string(i) + " >= " + std::to_string(models_.size()));
  }
  return *models_[i];
}

std::vector<std::string> ModelSwitcher::modelNames() const {
  std::vector<std::string> names;
  for (const auto& m : models_) names.push_back(m->name());
  return names;
}

void ModelSwitcher::replaceModel(std::size_t i, std::unique_ptr<StateTransitionModel> model) {
  if (i >= models_.size()) {
    throw std::out_of_range("ModelSwitcher::replaceModel: " + std::to_string(i) +
                            " >= " + std::to_string(models_.size()));
  }
  if (!model) throw std::invalid_argument("ModelSwitcher::replaceModel: the model is null");
  models_[i] = std::move(model);
}

void ModelSwitcher::evaluateAll(const Transition& transition, const Eigen::Vector2d& observed_px,
                                SwitchResult& result) const {
  const std::size_t n = models_.size();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  result.predictions.assign(n, Eigen::Vector2d::Constant(kNaN));
  result.errors.assign(n, kInf);
  result.responsibilities.assign(n, 0.0);
  result.unavailable.assign(n, std::string());
  result.responsible = -1;
  result.accounted = false;

  double max_exponent = -kInf;
  std::vector<double> exponent(n, -kInf);
  for (std::size_t i = 0; i < n; ++i) {
    try {
      result.predictions[i] = models_[i]->predict(transition);
    } catch (const PredictionUnavailable& e) {
      result.unavailable[i] = e.what();
      continue;
    }
    if (!result.predictions[i].allFinite()) {
      result.unavailable[i] = models_[i]->name() + ": a non-finite prediction";
      result.predictions[i] = Eigen::Vector2d::Constant(kNaN);
      continue;
    }
    result.errors[i] = (result.predictions[i] - observed_px).norm();
    exponent[i] = -result.errors[i] * result.errors[i] / (2.0 * config_.sigma_px * config_.sigma_px);
    max_exponent = std::max(max_exponent, exponent[i]);
  }
  if (max_exponent == -kInf) return;  // no model predicted

  // Softmax with the largest exponent subtracted: that term is exp(0) = 1, so the sum is >= 1.
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!result.unavailable[i].empty()) continue;
    result.responsibilities[i] = std::exp(exponent[i] - max_exponent);
    sum += result.responsibilities[i];
  }
  double best = -1.0, smallest_error = kInf;
  for (std::size_t i = 0; i < n; ++i) {
    result.responsibilities[i] /= sum;
    if (result.unavailable[i].empty() && result.responsibilities[i] > best) {
      best = result.responsibilities[i];
      result.responsible = static_cast<int>(i);
    }
    smallest_error = std::min(smallest_error, result.errors[i]);
  }
  result.accounted = smallest_error <= config_.account_threshold_px;
}

SwitchResult ModelSwitcher::evaluate(const Transition& transition, const Eigen::Vector2d& observed_px,
                                     bool allow_create) {
  if (!transition.isFinite()) throw std::invalid_argument("ModelSwitcher::evaluate: a non-finite transition");
  if (!observed_px.allFinite()) throw std::invalid_argument("ModelSwitcher::evaluate: a non-finite observation");
  SwitchResult result;
  evaluateAll(transition, observed_px, result);
  if (result.responsible < 0) {
    result.reason = "no model could predict";
    for (const std::string& why : result.unavailable) result.reason += "; " + why;
    return result;
  }
  if (result.accounted) return result;

  std::ostringstream why;
  why << "no model accounts for the transition (smallest error "
      << result.errors[static_cast<std::size_t>(result.responsible)] << " px > " << config_.account_threshold_px
      << " px)";
  if (!allow_create) {
    why << "; creation not allowed for this transition";
  } else if (!factory_) {
    why << "; no model factory";
  } else if (models_.size() >= static_cast<std::size_t>(config_.max_models)) {
    why << "; already " << models_.size() << " models (collision.switcher.max_models)";
  } else {
    std::unique_ptr<StateTransitionModel> created = factory_(transition, observed_px);
    if (!created) {
      why << "; the factory declined to create a model";
    } else {
      why << "; created model " << models_.size() << " (" << created->name() << ")";
      models_.push_back(std::move(created));
      evaluateAll(transition, observed_px, result);
      result.created = true;
    }
  }
  result.reason = why.str();
  return result;
}

}  // namespace collision
}  // namespace visual_collision_learning
