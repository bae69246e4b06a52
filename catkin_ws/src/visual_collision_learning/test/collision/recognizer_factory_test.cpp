#include "visual_collision_learning/collision/recognizer_factory.h"

#include <gtest/gtest.h>

#include <memory>

namespace collision = visual_collision_learning::collision;

TEST(RecognizerFactory, MakesEachRecognizerByName) {
  EXPECT_EQ(collision::recognizerNames(), (std::vector<std::string>{"paper", "consistent", "geometric"}));
  auto memory = std::make_shared<collision::CollisionFeatureMemory>();
  auto geometry = std::make_shared<collision::ContactGeometry>();
  for (const std::string& name : collision::recognizerNames()) {
    const auto r = collision::makeCollisionRecognizer(name, memory, geometry, {});
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->name(), name);
  }
}

TEST(RecognizerFactory, AnUnknownNameOrABadConfigNamesTheField) {
  auto memory = std::make_shared<collision::CollisionFeatureMemory>();
  auto geometry = std::make_shared<collision::ContactGeometry>();
  try {
    collision::makeCollisionRecognizer("oracle", memory, geometry, {});
    ADD_FAILURE() << "made an unknown recogniser";
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.recognizers");
    EXPECT_NE(std::string(e.what()).find("'oracle'"), std::string::npos) << e.what();
  }
  collision::RecognizerConfigs bad;
  bad.consistent.max_size_ratio = 0.5;
  bad.geometric.contact_distance_m = 0.0;
  try {
    collision::makeCollisionRecognizer("consistent", memory, geometry, bad);
    ADD_FAILURE();
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.consistent.max_size_ratio");
  }
  try {
    collision::makeCollisionRecognizer("geometric", memory, geometry, bad);
    ADD_FAILURE();
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.geometric.contact_distance_m");
  }
  EXPECT_NO_THROW(collision::makeCollisionRecognizer("paper", memory, geometry, bad));  // the others are ignored
  EXPECT_THROW(collision::makeCollisionRecognizer("paper", nullptr, geometry, {}), std::invalid_argument);
  EXPECT_THROW(collision::makeCollisionRecognizer("geometric", memory, nullptr, {}), std::invalid_argument);
}
