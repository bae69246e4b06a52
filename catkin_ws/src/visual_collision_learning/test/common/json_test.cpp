#include "visual_collision_learning/common/json.h"
#include "visual_collision_learning/common/atomic_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace vcl = visual_collision_learning;

TEST(Json, WritesNestedObjectsInInsertionOrder) {
  vcl::Json root = vcl::Json::object();
  root["b"] = 1;
  root["a"]["x"] = 0.5;
  root["a"]["name"] = "q\"1";
  root["nan"] = std::nan("");
  vcl::Json list = vcl::Json::array();
  list.push_back(true);
  list.push_back(2);
  root["list"] = list;
  EXPECT_EQ(root.dump(2),
            "{\n  \"b\": 1,\n  \"a\": {\n    \"x\": 0.5,\n    \"name\": \"q\\\"1\"\n  },\n  \"nan\": null,\n"
            "  \"list\": [true, 2]\n}\n");
}

TEST(Json, AtomicWriteReplacesTheFileWhole) {
  const std::string path = ::testing::TempDir() + "vcl_json_test.json";
  vcl::writeFileAtomically(path, "first");
  vcl::writeFileAtomically(path, "second");
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  EXPECT_EQ(s.str(), "second");
  std::remove(path.c_str());
}

TEST(Json, AtomicWriteIntoAMissingFolderThrowsNamingIt) {
  try {
    vcl::writeFileAtomically("/nonexistent_dir_vcl/metrics.json", "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_vcl/metrics.json"), std::string::npos);
  }
}
