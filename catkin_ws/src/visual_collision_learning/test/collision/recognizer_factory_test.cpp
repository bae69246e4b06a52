#include "visual_collision_learning/collision/recognizer_factory.h"

#include <gtest/gtest.h>

#include <memory>

namespace collision = visual_collision_learning::collision;

TEST(RecognizerFactory, MakesEachRecognizerByName) {
  EXPECT_EQ(collision::recognizerNames(), (std::vector<std::string>{"paper", "consistent"}));
  auto memory = std::make_shared<collision::CollisionFeatureMemory>();
  for (const std::string& name : collision::recognizerNames()) {
    const auto r = collision::makeCollisionRecognizer(name, memory, {}, {});
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->name(), name);
  }
}

TEST(RecognizerFactory, AnUnknownNameOrABadConfigNamesTheField) {
  auto memory = std::make_shared<collision::CollisionFeatureMemory>();
  try {
    collision::makeCollisionRecognizer("oracle", memory, {}, {});
    ADD_FAILURE() << "made an unknown recogniser";
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.recognizers");
    EXPECT_NE(std::string(e.what()).find("'oracle'"), std::string::npos) << e.what();
  }
  collision::ConsistentRecognizerConfig bad;
  bad.max_size_ratio = 0.5;
  try {
    collision::makeCollisionRecognizer("consistent", memory, {}, bad);
    ADD_FAILURE();
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.consistent.max_size_ratio");
  }
  EXPECT_NO_THROW(collision::makeCollisionRecognizer("paper", memory, {}, bad));  // the other config is ignored
  EXPECT_THROW(collision::makeCollisionRecognizer("paper", nullptr, {}, {}), std::invalid_argument);
}
