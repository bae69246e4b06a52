#include "visual_collision_learning/experiment/phase.h"

#include "visual_collision_learning/common/config_error.h"

#include <gtest/gtest.h>

namespace ex = visual_collision_learning::experiment;
using visual_collision_learning::ConfigError;

TEST(PhaseRegistry, AllRunsEveryPhaseInRegistryOrder) {
  const std::vector<std::string> all = ex::parsePhaseList("all");
  ASSERT_EQ(all.size(), ex::phaseRegistry().size());
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(all[k], ex::phaseRegistry()[k].name);
  EXPECT_EQ(all.front(), "body_acquisition");
}

TEST(PhaseRegistry, ListsAreTrimmedAndKeepTheirOrder) {
  EXPECT_EQ(ex::parsePhaseList(" jacobian_learning , body_acquisition,"),
            (std::vector<std::string>{"jacobian_learning", "body_acquisition"}));
}

TEST(PhaseRegistry, UnknownRepeatedOrEmptyListsAreRefusedNamingThePhases) {
  try {
    ex::parsePhaseList("body_acquisition,reching");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "phases");
    EXPECT_NE(std::string(e.what()).find("unknown phase 'reching'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("body_acquisition, jacobian_learning"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ex::parsePhaseList("body_acquisition,body_acquisition"), ConfigError);
  EXPECT_THROW(ex::parsePhaseList(" , "), ConfigError);
}

TEST(PhaseRegistry, MakePhasesReadsEachPhasesOwnSectionAndNamesAMissingKey) {
  ex::MapConfigSource body("/driver/body_acquisition", {{"poses", {3}}, {"min_step", {0.03}}, {"max_step", {0.05}}});
  try {
    ex::makePhases({"body_acquisition"}, [&](const std::string&) -> ex::ConfigSource& { return body; });
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "/driver/body_acquisition/body_timeout");
  }
  body.set("body_timeout", {2.0});
  std::vector<std::string> asked;
  auto phases = ex::makePhases({"body_acquisition"}, [&](const std::string& name) -> ex::ConfigSource& {
    asked.push_back(name);
    return body;
  });
  ASSERT_EQ(phases.size(), 1u);
  EXPECT_EQ(asked, std::vector<std::string>{"body_acquisition"});
  EXPECT_EQ(phases[0].name, "body_acquisition");
}

TEST(PhaseRegistry, ConfigValuesAreRangeChecked) {
  ex::MapConfigSource c("/d", {{"poses", {2.5}}});
  EXPECT_THROW(c.integer("poses", 1, 10), ConfigError);
  c.set("poses", {0});
  EXPECT_THROW(c.integer("poses", 1, 10), ConfigError);
  c.set("poses", {1, 2});
  EXPECT_THROW(c.number("poses"), ConfigError);
  c.set("dq", {0.1});
  EXPECT_THROW(c.numbers("dq", 2), ConfigError);
}
