#include "visual_collision_learning/collision/model_switcher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "visual_collision_learning/collision/jacobian_transition_model.h"
#include "visual_collision_learning/collision/static_transition_model.h"

namespace collision = visual_collision_learning::collision;
namespace jac = visual_collision_learning::jacobian;

namespace {

/// Predicts x + offset: a model whose error against x_obs = x is |offset|.
class ShiftModel : public collision::StateTransitionModel {
 public:
  ShiftModel(std::string name, Eigen::Vector2d offset) : name_(std::move(name)), offset_(offset) {}
  std::string name() const override { return name_; }
  Eigen::Vector2d predict(const collision::Transition& t) const override { return t.x + offset_; }

 private:
  std::string name_;
  Eigen::Vector2d offset_;
};

std::vector<std::unique_ptr<collision::StateTransitionModel>> shifts(const std::vector<Eigen::Vector2d>& offsets) {
  std::vector<std::unique_ptr<collision::StateTransitionModel>> models;
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    models.push_back(std::make_unique<ShiftModel>("shift" + std::to_string(i), offsets[i]));
  }
  return models;
}

collision::Transition at(const Eigen::Vector2d& x, const Eigen::Vector2d& dq = Eigen::Vector2d(0.1, 0.0)) {
  collision::Transition t;
  t.x = x;
  t.q = Eigen::Vector2d(0.2, 1.5);
  t.dq = dq;
  return t;
}

/// J = 100 I px/rad everywhere: dq = (0.1, 0) moves the body by (10, 0) px.
std::shared_ptr<const jac::JacobianGrid> uniformGrid() {
  auto grid = std::make_shared<jac::JacobianGrid>();
  for (int i = 0; i < grid->spec().n1; ++i) {
    for (int j = 0; j < grid->spec().n2; ++j) {
      jac::JacobianCell c;
      c.valid = true;
      c.J = 100.0 * Eigen::Matrix2d::Identity();
      grid->setCell(i, j, c);
    }
  }
  return grid;
}

std::vector<std::unique_ptr<collision::StateTransitionModel>> jacobianOnly(
    std::shared_ptr<const jac::JacobianGrid> grid) {
  std::vector<std::unique_ptr<collision::StateTransitionModel>> models;
  models.push_back(std::make_unique<collision::JacobianTransitionModel>(std::move(grid)));
  return models;
}

std::unique_ptr<collision::StateTransitionModel> makeStatic(const collision::Transition&, const Eigen::Vector2d&) {
  return std::make_unique<collision::StaticTransitionModel>();
}

collision::ModelSwitcherConfig config(double sigma, double threshold = 6.0, int max_models = 2) {
  collision::ModelSwitcherConfig c;
  c.sigma_px = sigma;
  c.account_threshold_px = threshold;
  c.max_models = max_models;
  return c;
}

}  // namespace

TEST(ModelSwitcher, ResponsibilitiesOfErrors0And10WithSigma5) {
  // e = (0, 10), sigma = 5: exponents -e^2 / 50 = (0, -2); lambda = (1, e^-2) / (1 + e^-2).
  collision::ModelSwitcher switcher(shifts({{0, 0}, {6, 8}}), nullptr, config(5.0, 20.0));
  const Eigen::Vector2d x(50, 60);
  const collision::SwitchResult r = switcher.evaluate(at(x), x);
  ASSERT_EQ(r.errors.size(), 2u);
  EXPECT_DOUBLE_EQ(r.errors[0], 0.0);
  EXPECT_DOUBLE_EQ(r.errors[1], 10.0);
  EXPECT_NEAR(r.responsibilities[0], 1.0 / (1.0 + std::exp(-2.0)), 1e-15);             // 0.8807970779778823
  EXPECT_NEAR(r.responsibilities[1], std::exp(-2.0) / (1.0 + std::exp(-2.0)), 1e-15);  // 0.11920292202211755
  EXPECT_NEAR(r.responsibilities[0], 0.8807970779778823, 1e-15);
  EXPECT_EQ(r.responsible, 0);
  EXPECT_TRUE(r.accounted);
  EXPECT_FALSE(r.created);
  EXPECT_DOUBLE_EQ(r.predictions[1].x(), 56.0);
  EXPECT_DOUBLE_EQ(r.predictions[1].y(), 68.0);
}

TEST(ModelSwitcher, AnotherSigmaFromTheNextTransitionOnTheModelsKept) {
  collision::ModelSwitcher switcher(shifts({{0, 0}, {6, 8}}), nullptr, config(1.0, 20.0));
  const Eigen::Vector2d x(50, 60);
  switcher.setConfig(config(5.0, 20.0));  // a live sigma (collision_learner/live)
  const collision::SwitchResult r = switcher.evaluate(at(x), x);
  EXPECT_EQ(switcher.modelCount(), 2u);
  EXPECT_NEAR(r.responsibilities[0], 1.0 / (1.0 + std::exp(-2.0)), 1e-15);  // as with sigma 5 from the start
  EXPECT_THROW(switcher.setConfig(config(0.0, 20.0)), collision::ConfigError);
  collision::ModelSwitcherConfig fewer = config(5.0, 20.0);
  fewer.max_models = 1;  // two models are made: refused, nothing changes
  EXPECT_THROW(switcher.setConfig(fewer), collision::ConfigError);
  EXPECT_DOUBLE_EQ(switcher.config().sigma_px, 5.0);
}

TEST(ModelSwitcher, ThreeModelsAndTheArgmax) {
  // e = (10, 0, 5), sigma = 5: exponents (-2, 0, -0.5).
  collision::ModelSwitcher switcher(shifts({{10, 0}, {0, 0}, {0, -5}}), nullptr, config(5.0, 20.0, 3));
  const collision::SwitchResult r = switcher.evaluate(at({0, 0}), {0, 0});
  const double z = std::exp(-2.0) + 1.0 + std::exp(-0.5);
  EXPECT_NEAR(r.responsibilities[0], std::exp(-2.0) / z, 1e-15);
  EXPECT_NEAR(r.responsibilities[1], 1.0 / z, 1e-15);
  EXPECT_NEAR(r.responsibilities[2], std::exp(-0.5) / z, 1e-15);
  EXPECT_EQ(r.responsible, 1);
}

TEST(ModelSwitcher, LargeErrorsDoNotUnderflow) {
  // e = (1000, 1001), sigma = 10: exponents -5000 and -5010.005 both underflow exp() to 0 (0/0 done naively);
  // with the largest subtracted they are 0 and -(1001^2 - 1000^2) / 200 = -10.005.
  collision::ModelSwitcher switcher(shifts({{1000, 0}, {0, 1001}}), nullptr, config(10.0, 2000.0));
  const collision::SwitchResult r = switcher.evaluate(at({0, 0}), {0, 0});
  EXPECT_NEAR(r.responsibilities[0], 1.0 / (1.0 + std::exp(-10.005)), 1e-12);
  EXPECT_NEAR(r.responsibilities[1], std::exp(-10.005) / (1.0 + std::exp(-10.005)), 1e-12);
  EXPECT_EQ(r.responsible, 0);
}

TEST(ModelSwitcher, ABlockedTransitionCreatesTheStaticModelOnceThenSelectsIt) {
  collision::ModelSwitcher switcher(jacobianOnly(uniformGrid()), &makeStatic, config(3.0));
  ASSERT_EQ(switcher.modelCount(), 1u);
  EXPECT_EQ(switcher.model(0).name(), "jacobian");

  // Blocked: the Jacobian predicts (110, 100), the body stays at (100, 100): e0 = 10 px > 6 px.
  const Eigen::Vector2d x(100, 100);
  const collision::SwitchResult first = switcher.evaluate(at(x), x);
  EXPECT_TRUE(first.created);
  ASSERT_EQ(switcher.modelCount(), 2u);
  EXPECT_EQ(switcher.model(1).name(), "static");
  EXPECT_EQ(switcher.modelNames(), (std::vector<std::string>{"jacobian", "static"}));
  ASSERT_EQ(first.errors.size(), 2u);
  EXPECT_NEAR(first.errors[0], 10.0, 1e-12);
  EXPECT_EQ(first.errors[1], 0.0);
  // Exponents -100 / 18 and 0.
  EXPECT_NEAR(first.responsibilities[1], 1.0 / (1.0 + std::exp(-100.0 / 18.0)), 1e-12);
  EXPECT_EQ(first.responsible, 1);
  EXPECT_TRUE(first.accounted);
  EXPECT_NE(first.reason.find("created model 1 (static)"), std::string::npos) << first.reason;

  // Blocked again, the body creeps 0.5 px: the static model accounts (0.5 <= 6), nothing is created.
  const collision::SwitchResult second = switcher.evaluate(at(x), x + Eigen::Vector2d(0.5, 0.0));
  EXPECT_FALSE(second.created);
  EXPECT_EQ(switcher.modelCount(), 2u);
  EXPECT_EQ(second.responsible, 1);
  EXPECT_NEAR(second.errors[0], 9.5, 1e-12);
  EXPECT_NEAR(second.errors[1], 0.5, 1e-12);

  // A free transition afterwards: the Jacobian model is responsible again.
  const collision::SwitchResult free = switcher.evaluate(at(x), x + Eigen::Vector2d(10.3, -0.4));
  EXPECT_EQ(free.responsible, 0);
  EXPECT_NEAR(free.errors[0], 0.5, 1e-12);
  EXPECT_FALSE(free.created);
}

TEST(ModelSwitcher, AFreeTransitionKeepsModel0AndCreatesNothing) {
  collision::ModelSwitcher switcher(jacobianOnly(uniformGrid()), &makeStatic, config(3.0));
  const Eigen::Vector2d x(100, 100);
  const collision::SwitchResult r = switcher.evaluate(at(x), x + Eigen::Vector2d(10.3, -0.4));
  EXPECT_EQ(r.responsible, 0);
  EXPECT_NEAR(r.errors[0], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(r.responsibilities[0], 1.0);
  EXPECT_FALSE(r.created);
  EXPECT_TRUE(r.accounted);
  EXPECT_EQ(switcher.modelCount(), 1u);
}

TEST(ModelSwitcher, CreationCanBeRefusedCappedOrDeclined) {
  const Eigen::Vector2d x(100, 100);
  {
    collision::ModelSwitcher switcher(jacobianOnly(uniformGrid()), &makeStatic, config(3.0));
    const collision::SwitchResult r = switcher.evaluate(at(x), x, /*allow_create=*/false);
    EXPECT_FALSE(r.created);
    EXPECT_FALSE(r.accounted);
    EXPECT_EQ(r.responsible, 0);  // the only model, even though it does not account
    EXPECT_EQ(switcher.modelCount(), 1u);
    EXPECT_NE(r.reason.find("creation not allowed"), std::string::npos) << r.reason;
  }
  {
    collision::ModelSwitcher switcher(jacobianOnly(uniformGrid()), &makeStatic, config(3.0, 6.0, 1));
    const collision::SwitchResult r = switcher.evaluate(at(x), x);
    EXPECT_FALSE(r.created);
    EXPECT_NE(r.reason.find("max_models"), std::string::npos) << r.reason;
  }
  {
    collision::ModelSwitcher switcher(
        jacobianOnly(uniformGrid()),
        [](const collision::Transition&, const Eigen::Vector2d&) {
          return std::unique_ptr<collision::StateTransitionModel>();
        },
        config(3.0));
    const collision::SwitchResult r = switcher.evaluate(at(x), x);
    EXPECT_FALSE(r.created);
    EXPECT_NE(r.reason.find("declined"), std::string::npos) << r.reason;
  }
  {
    // Two models that both fail, max_models = 2: no third one.
    collision::ModelSwitcher switcher(jacobianOnly(uniformGrid()), &makeStatic, config(3.0));
    switcher.evaluate(at(x), x);
    ASSERT_EQ(switcher.modelCount(), 2u);
    const collision::SwitchResult r = switcher.evaluate(at(x), x + Eigen::Vector2d(0, 50));
    EXPECT_FALSE(r.created);
    EXPECT_EQ(switcher.modelCount(), 2u);
  }
}

TEST(ModelSwitcher, AModelThatCannotPredictIsCountedOut) {
  auto empty_grid = std::make_shared<jac::JacobianGrid>();
  const Eigen::Vector2d x(100, 100);
  {
    collision::ModelSwitcher switcher(jacobianOnly(empty_grid), &makeStatic, config(3.0));
    const collision::SwitchResult r = switcher.evaluate(at(x), x);
    EXPECT_EQ(r.responsible, -1);
    EXPECT_FALSE(r.created);  // nothing was tried, so nothing failed to account
    EXPECT_TRUE(std::isinf(r.errors[0]));
    EXPECT_TRUE(std::isnan(r.predictions[0].x()));
    EXPECT_EQ(r.responsibilities[0], 0.0);
    EXPECT_NE(r.unavailable[0].find("no valid cell"), std::string::npos) << r.unavailable[0];
    EXPECT_NE(r.reason.find("no model could predict"), std::string::npos) << r.reason;
  }
  {
    auto models = jacobianOnly(empty_grid);
    models.push_back(std::make_unique<collision::StaticTransitionModel>());
    collision::ModelSwitcher switcher(std::move(models), nullptr, config(3.0));
    const collision::SwitchResult r = switcher.evaluate(at(x), x);
    EXPECT_EQ(r.responsible, 1);
    EXPECT_EQ(r.responsibilities[0], 0.0);
    EXPECT_EQ(r.responsibilities[1], 1.0);
  }
}

TEST(ModelSwitcher, ReplacingModel0) {
  collision::ModelSwitcher switcher(jacobianOnly(std::make_shared<jac::JacobianGrid>()), &makeStatic, config(3.0));
  switcher.replaceModel(0, std::make_unique<collision::JacobianTransitionModel>(uniformGrid()));
  const Eigen::Vector2d x(100, 100);
  EXPECT_EQ(switcher.evaluate(at(x), x + Eigen::Vector2d(10, 0)).responsible, 0);
  EXPECT_THROW(switcher.replaceModel(1, std::make_unique<collision::StaticTransitionModel>()), std::out_of_range);
  EXPECT_THROW(switcher.replaceModel(0, nullptr), std::invalid_argument);
  EXPECT_THROW(switcher.model(1), std::out_of_range);
}

TEST(ModelSwitcher, RejectsBadModelListsAndInputs) {
  EXPECT_THROW(collision::ModelSwitcher({}, &makeStatic), std::invalid_argument);
  std::vector<std::unique_ptr<collision::StateTransitionModel>> with_null;
  with_null.push_back(nullptr);
  EXPECT_THROW(collision::ModelSwitcher(std::move(with_null), &makeStatic), std::invalid_argument);
  EXPECT_THROW(collision::ModelSwitcher(shifts({{0, 0}, {1, 0}, {2, 0}}), nullptr, config(3.0, 6.0, 2)),
               std::invalid_argument);
  collision::ModelSwitcher switcher(shifts({{0, 0}}), nullptr, config(3.0));
  EXPECT_THROW(switcher.evaluate(at({0, 0}), {std::numeric_limits<double>::quiet_NaN(), 0}), std::invalid_argument);
  EXPECT_THROW(switcher.evaluate(collision::Transition(), {0, 0}), std::invalid_argument);
}

TEST(ModelSwitcherConfig, ValidationNamesTheField) {
  auto expectField = [](collision::ModelSwitcherConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const collision::ConfigError& e) {
      EXPECT_EQ(e.parameter(), field);
      EXPECT_NE(std::string(e.what()).find(field + ": must be"), std::string::npos) << e.what();
    }
  };
  collision::ModelSwitcherConfig c;
  EXPECT_NO_THROW(c.validate());
  c.sigma_px = 0.0;
  expectField(c, "collision.switcher.sigma_px");
  c = collision::ModelSwitcherConfig();
  c.account_threshold_px = std::numeric_limits<double>::quiet_NaN();
  expectField(c, "collision.switcher.account_threshold_px");
  c = collision::ModelSwitcherConfig();
  c.max_models = 0;
  expectField(c, "collision.switcher.max_models");
  EXPECT_THROW(collision::ModelSwitcher(shifts({{0, 0}}), nullptr, config(-1.0)), collision::ConfigError);
}
