// Every model file kind a run writes — noise store, body model, Jacobian grid, collision features, contact geometry,
// planner model —
// against every way a file can be unusable: corrupt (an edited value), truncated, another format version, made for
// another arm (descriptor length, grid spec, planner grid), and a save interrupted before its rename. Each is refused
// naming the file and the reason, and left byte for byte as it was. The per-kind tests (test/<module>/) go into each
// format's details; this is the matrix that says no kind was forgotten. It links the nodelets' library because that
// holds every module (and the planner's loadPlanner, which checks the configured grid).
#include "../../src/nodelets/planner_conversions.h"
#include "../support/model_file_test_support.h"

#include "visual_collision_learning/collision/collision_feature_memory.h"
#include "visual_collision_learning/collision/contact_geometry.h"
#include "visual_collision_learning/jacobian/jacobian_estimator.h"
#include "visual_collision_learning/jacobian/jacobian_grid_io.h"
#include "visual_collision_learning/planning/planner_model.h"
#include "visual_collision_learning/vision/body_model.h"
#include "visual_collision_learning/vision/noise_feature_store.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace vcl = visual_collision_learning;
namespace support = vcl::test_support;
namespace vision = vcl::vision;
namespace jac = vcl::jacobian;
namespace collision = vcl::collision;
namespace planning = vcl::planning;

namespace {

// ------------------------------------------------------------------------------------------- one sample per kind

vision::FeatureSet features(int n) {
  vision::FeatureSet set;
  set.descriptors = cv::Mat::zeros(n, vision::kDescriptorSize, CV_32F);
  for (int k = 0; k < n; ++k) {
    set.keypoints.push_back({static_cast<float>(k), 2.0f * k, 1.5f + k, 10.0f * k, 0.01f * k, k + 1});
    set.descriptors.at<float>(k, k % vision::kDescriptorSize) = 100.0f + k;
  }
  return set;
}

void saveNoiseStore(const std::string& path, int n) {
  vision::NoiseFeatureStore store;
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) all[static_cast<std::size_t>(k)] = k;
  store.add(features(n), all);
  store.save(path);
}

void saveBodyModel(const std::string& path, int n) {
  std::vector<vision::BodyModelEntry> entries(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    vision::BodyModelEntry& e = entries[static_cast<std::size_t>(k)];
    e.position = cv::Point2d(10.0 * k, -3.0 * k);
    e.angle_deg = 7.0 * k;
    e.size = 2.0 + k;
    e.descriptor[static_cast<std::size_t>(k % vision::kDescriptorSize)] = 50.0f;
  }
  vision::BodyModel model(entries, cv::Point2d(11.0, 12.0), 5.0);
  model.setImageSize(cv::Size(640, 480));
  model.save(path);
}

/// What the body tracker does with a loaded model: refuses it for frames of another size.
void loadBodyModelFor(const std::string& path, const cv::Size& frames) {
  const std::string mismatch = vision::BodyModel::load(path).imageSizeMismatch(frames);
  if (!mismatch.empty()) throw vision::BodyModelFileError(path, mismatch);
}

jac::JacobianGridSpec gridSpec() {
  jac::JacobianGridSpec spec;
  spec.n1 = 3;
  spec.n2 = 4;
  spec.q_min = Eigen::Vector2d(0.0, 0.5);
  spec.q_max = Eigen::Vector2d(1.5, 2.5);
  return spec;
}

void saveJacobian(const std::string& path, int n) {
  jac::JacobianGrid grid(gridSpec());
  for (int k = 0; k < std::min(n, 12); ++k) {
    jac::JacobianCell c;
    c.valid = true;
    c.J << 100.0 + k, 20.0, -30.0, 50.0 + k;
    c.samples = 4;
    c.residual_rms_px = 0.5;
    c.condition = 2.0;
    grid.setCell(k % 3, k / 3, c);
  }
  jac::saveJacobianGrid(grid, path);
}

/// What the Jacobian estimator loads with a configured spec (the other-arm check is the estimator's).
void loadJacobian(const std::string& path, const jac::JacobianGridSpec& spec) {
  jac::JacobianEstimatorConfig c;
  c.grid = spec;
  jac::JacobianEstimator(c).load(path);
}

void saveCollisionFeatures(const std::string& path, int n) {
  collision::CollisionMemoryConfig config;
  config.dedup_distance = 0.0;  // keep every one
  collision::CollisionFeatureMemory memory(config);
  const vision::FeatureSet set = features(n);
  for (int k = 0; k < n; ++k) {
    memory.add(collision::CollisionFeature::fromFrame(set, k, Eigen::Vector2d(0.1 * k, 1.0), Eigen::Vector2d(0.05, 0.0),
                                                      Eigen::Vector2d(100.0, 80.0 + k)));
  }
  memory.save(path);
}

void saveContactGeometry(const std::string& path, int n) {
  collision::ContactGeometry g;
  g.table.normal = Eigen::Vector3d(0.0, 0.0, -1.0);
  g.table.offset = 0.91;
  g.learning_frames = 12;
  for (int k = 0; k < std::max(3, n); ++k) {
    collision::ObstacleFeature f;
    f.point = Eigen::Vector3d(0.01 * k, 0.02 * (k % 2), 0.76);
    f.pixel = Eigen::Vector2d(300.0 + k, 200.0);
    f.size = 4.0f;
    f.descriptor[static_cast<std::size_t>(k % vision::kDescriptorSize)] = 100.0f + k;
    g.obstacle.push_back(f);
  }
  for (int k = 0; k < n; ++k) g.locus.emplace_back(0.1, 0.001 * k, 0.8);
  g.save(path);
}

void savePlanner(const std::string& path, int n) {
  planning::PlannerModel m;
  m.grid = {141.25, 389.5, 77.75, 266.5, 10, 8};
  for (int k = 0; k < std::min(n, 40); ++k) m.blocked.push_back({20 + k, planning::Action::kUp});  // rows 2 to 5
  planning::savePlannerModel(m, path);
}

/// What the grid planner loads (loadPlanner: the file, then the configured m1 x m2); throws what it reports.
void loadPlanner(const std::string& path, int m1, int m2) {
  vcl::PlannerParams params;
  params.load_model = path;
  params.m1 = m1;
  params.m2 = m2;
  std::string message;
  if (!vcl::loadPlanner(params, message)) throw std::runtime_error(message);
}

// --------------------------------------------------------------------------------------------------- the matrix

/// One way of making a good file unusable: an edit of its bytes and the loader that must refuse it.
struct Refusal {
  std::string name;
  std::function<std::string(const std::string&)> edit;
  std::function<void(const std::string&)> load;  // the configured loader, or one configured for another arm
  std::string expected;                            // in what()
};

struct ModelKind {
  std::string kind, file_name;
  std::function<void(const std::string&, int)> save;  // a model of about n entries
  std::function<void(const std::string&)> load;
  std::vector<Refusal> refusals;
};

std::string truncate(const std::string& bytes) { return bytes.substr(0, bytes.size() / 2); }

std::vector<ModelKind> kinds() {
  using support::replaceOnce;
  auto noise_load = [](const std::string& p) { vision::NoiseFeatureStore::load(p); };
  auto body_load = [](const std::string& p) { vision::BodyModel::load(p); };
  auto jacobian_load = [](const std::string& p) { loadJacobian(p, gridSpec()); };
  auto collision_load = [](const std::string& p) { collision::CollisionFeatureMemory::load(p); };
  auto geometry_load = [](const std::string& p) { collision::ContactGeometry::load(p); };
  auto planner_load = [](const std::string& p) { loadPlanner(p, 10, 8); };
  auto byte = [](std::size_t at, char value) {
    return [at, value](std::string b) {
      b.at(at) = value;
      return b;
    };
  };
  auto text = [](const std::string& from, const std::string& to) {
    return [from, to](const std::string& b) { return support::replaceOnce(b, from, to); };
  };
  return {
      {"noise store", "noise_features.yml", saveNoiseStore, noise_load,
       {{"corrupt", byte(24 + 24 + 100, '\x7f'), noise_load, "checksum mismatch"},
        {"truncated", truncate, noise_load, "truncated"},
        {"version", byte(8, 3), noise_load, "unsupported format version 3"},
        {"another descriptor length", byte(12, 64), noise_load, "descriptor size 64"}}},
      {"body model", "body_model.yml", saveBodyModel, body_load,
       {{"corrupt", text("support: 1", "support: 2"), body_load, "checksum mismatch"},
        {"truncated", truncate, body_load, "truncated"},
        {"version", text("version: 2\n", "version: 1\n"), body_load, "unsupported format version 1"},
        {"another descriptor length", text("descriptor_size: 128", "descriptor_size: 64"), body_load,
         "descriptor size 64, expected 128"},
        {"another camera's image size", [](const std::string& b) { return b; },
         [](const std::string& p) { loadBodyModelFor(p, cv::Size(320, 240)); },
         "for another camera: learnt on 640x480 images, these are 320x240"}}},
      {"jacobian grid", "jacobian.yml", saveJacobian, jacobian_load,
       {{"corrupt", text("residual_rms_px: 0.5", "residual_rms_px: 0.6"), jacobian_load, "checksum mismatch"},
        {"truncated", truncate, jacobian_load, "truncated"},
        {"version", text("version: 1\n", "version: 2\n"), jacobian_load, "unsupported format version 2"},
        {"another arm's joint range", [](const std::string& b) { return b; },
         [](const std::string& p) {
           jac::JacobianGridSpec other = gridSpec();
           other.q_max[1] = 2.0;
           loadJacobian(p, other);
         },
         "for another arm or grid"},
        {"another grid", [](const std::string& b) { return b; },
         [](const std::string& p) {
           jac::JacobianGridSpec other = gridSpec();
           other.n2 = 5;
           loadJacobian(p, other);
         },
         "for another arm or grid"}}},
      {"collision features", "collision_features.yml", saveCollisionFeatures, collision_load,
       {{"corrupt", text("body: [100, 81]", "body: [100, 82]"), collision_load, "checksum mismatch"},
        {"truncated", truncate, collision_load, "truncated"},
        {"version", text("version: 1\n", "version: 2\n"), collision_load, "unsupported format version 2"},
        {"another descriptor length", text("descriptor_size: 128", "descriptor_size: 64"), collision_load,
         "descriptor size 64, expected 128"}}},
      {"contact geometry", "contact_geometry.yml", saveContactGeometry, geometry_load,
       {{"corrupt", text("learning_frames: 12", "learning_frames: 13"), geometry_load, "checksum mismatch"},
        {"truncated", truncate, geometry_load, "truncated"},
        {"version", text("version: 1\n", "version: 2\n"), geometry_load, "unsupported format version 2"},
        {"another descriptor length", text("descriptor_size: 128", "descriptor_size: 64"), geometry_load,
         "descriptor size 64, expected 128"}}},
      {"planner model", "planner.yml", savePlanner, planner_load,
       {{"corrupt", text("x_max: 389.5", "x_max: 389.25"), planner_load, "checksum mismatch"},
        {"truncated", truncate, planner_load, "truncated"},
        {"version", text("version: 1\n", "version: 2\n"), planner_load, "unsupported format version 2"},
        {"another grid", [](const std::string& b) { return b; }, [](const std::string& p) { loadPlanner(p, 12, 8); },
         "for another grid"}}},
  };
}

class ModelFiles : public support::TemporaryFileTest {
 protected:
  ModelFiles() : TemporaryFileTest("vcl_model_files_test", "unused") {}
  std::string pathOf(const ModelKind& k) const { return (dir_ / k.file_name).string(); }
};

/// Runs `save` in a child process allowed to write only `limit` bytes to a file: the kernel ends it (SIGXFSZ)
/// in the middle of writing the temporary, before the rename, as a crash or a power cut would. With
/// `ignore_signal` the write fails with EFBIG instead and save() throws. The child's status.
int saveInterrupted(const std::function<void()>& save, rlim_t limit, bool ignore_signal) {
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGXFSZ, ignore_signal ? SIG_IGN : SIG_DFL);
    const rlimit no_core{0, 0}, small{limit, limit};
    ::setrlimit(RLIMIT_CORE, &no_core);
    ::setrlimit(RLIMIT_FSIZE, &small);
    try {
      save();
    } catch (const std::exception&) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return status;
}

}  // namespace

TEST_F(ModelFiles, EveryKindRoundTripsThroughItsLoader) {
  for (const ModelKind& k : kinds()) {
    SCOPED_TRACE(k.kind);
    k.save(pathOf(k), 6);
    EXPECT_NO_THROW(k.load(pathOf(k)));
  }
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"body_model.yml", "collision_features.yml", "contact_geometry.yml",
                                             "jacobian.yml", "noise_features.yml", "planner.yml"}))
      << "no temporary file left behind";
}

TEST_F(ModelFiles, EveryKindRefusesCorruptTruncatedOtherVersionAndOtherArmFilesNamingThemAndLeavesThemAlone) {
  for (const ModelKind& k : kinds()) {
    const std::string path = pathOf(k);
    k.save(path, 6);
    const std::string good = support::readAll(path);
    ASSERT_FALSE(good.empty()) << k.kind;
    std::vector<std::string> covered;
    for (const Refusal& r : k.refusals) {
      SCOPED_TRACE(k.kind + ": " + r.name);
      covered.push_back(r.name.substr(0, r.name.find(' ')));
      const std::string bad = r.edit(good);
      support::writeAll(path, bad);
      try {
        r.load(path);
        ADD_FAILURE() << "loaded";
      } catch (const std::exception& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("'" + path + "'"), std::string::npos) << what;
        EXPECT_NE(what.find(r.expected), std::string::npos) << what;
      }
      EXPECT_EQ(support::readAll(path), bad) << "the loader changed the refused file";
    }
    for (const char* needed : {"corrupt", "truncated", "version", "another"}) {
      EXPECT_NE(std::find(covered.begin(), covered.end(), needed), covered.end()) << k.kind << " lacks " << needed;
    }
  }
}

TEST_F(ModelFiles, ASaveKilledBeforeItsRenameLeavesTheOldFileWhole) {
  for (const ModelKind& k : kinds()) {
    SCOPED_TRACE(k.kind);
    const std::string path = pathOf(k);
    k.save(path, 3);
    const std::string old = support::readAll(path);
    const int status = saveInterrupted([&] { k.save(path, 60); }, 64, false);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child was to die writing, status " << status;
    EXPECT_EQ(WTERMSIG(status), SIGXFSZ);
    EXPECT_EQ(support::readAll(path), old) << "the interrupted save reached the file";
    EXPECT_NO_THROW(k.load(path));
    // What the crash left: at most a partial "<file>.tmp.<pid>", which no loader reads; the next save works.
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(k.file_name + ".tmp.", 0) == 0) {
        EXPECT_LE(std::filesystem::file_size(entry.path()), 64u);
        std::filesystem::remove(entry.path());
      }
    }
    k.save(path, 60);
    EXPECT_NE(support::readAll(path), old);
    EXPECT_NO_THROW(k.load(path));
  }
}

TEST_F(ModelFiles, ASaveThatFailsBeforeItsRenameThrowsLeavesTheOldFileAndNoTemporary) {
  for (const ModelKind& k : kinds()) {
    SCOPED_TRACE(k.kind);
    const std::string path = pathOf(k);
    k.save(path, 3);
    const std::string old = support::readAll(path);
    const int status = saveInterrupted([&] { k.save(path, 60); }, 64, true);
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 3) << "save() was to throw (EFBIG)";
    EXPECT_EQ(support::readAll(path), old);
    EXPECT_NO_THROW(k.load(path));
  }
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
  EXPECT_EQ(names.size(), 6u) << "a failed save removes its temporary";
}
