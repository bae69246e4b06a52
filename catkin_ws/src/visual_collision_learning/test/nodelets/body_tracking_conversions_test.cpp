#include "../../src/nodelets/body_tracking_conversions.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace vcl = visual_collision_learning;

TEST(BodyTrackingConversions, SaveBodyModelMakesAFreshModelsFolder) {
  std::vector<vcl::vision::BodyModelEntry> entries(3);
  for (int k = 0; k < 3; ++k) {
    vcl::vision::BodyModelEntry& e = entries[static_cast<std::size_t>(k)];
    e.position = cv::Point2d(10.0 * k, 5.0);
    e.size = 2.0 + k;
    e.descriptor[static_cast<std::size_t>(k)] = 50.0f;
  }
  vcl::vision::BodyModel model(entries, cv::Point2d(11.0, 12.0), 3.0);
  model.setImageSize(cv::Size(640, 480));
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "vcl_body_model_fresh_results";
  std::filesystem::remove_all(dir);
  const std::string path = (dir / "models" / "body_model.yml").string();
  vcl::saveBodyModel(model, path);  // results_dir/models does not exist yet
  EXPECT_EQ(vcl::vision::BodyModel::load(path).size(), 3u);
  std::filesystem::remove_all(dir);
}
