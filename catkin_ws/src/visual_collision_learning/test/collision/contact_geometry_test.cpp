#include "visual_collision_learning/collision/contact_geometry.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "synthetic_depth_scene.h"

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;
using namespace collision::testing;

namespace {

/// A learning session: a box (its features 10 cm above the table), the table's own texture, the arm's base (static,
/// 4 cm high, far from the box) and the arm (a link that moves every frame), the arm blocked at the box's side.
struct Session {
  std::mt19937 rng{11};
  std::vector<Eigen::Vector3d> box, table, base;
  std::vector<std::vector<float>> box_d, table_d, base_d, arm_d;

  Session() {
    for (int i = 0; i < 20; ++i) {
      box.emplace_back(0.10 + 0.004 * (i % 5), -0.02 + 0.01 * (i / 5), 0.9);
      box_d.push_back(randomDescriptor(rng));
    }
    for (int i = 0; i < 30; ++i) {
      table.emplace_back(-0.2 + 0.013 * i, 0.1, kTable);
      table_d.push_back(randomDescriptor(rng));
    }
    for (int i = 0; i < 8; ++i) {
      base.emplace_back(-0.2 + 0.005 * i, -0.1, 0.96);
      base_d.push_back(randomDescriptor(rng));
    }
    for (int i = 0; i < 10; ++i) arm_d.push_back(randomDescriptor(rng));
    // A stray static feature nearer the contact postures than the box, alone: too few for a pose.
    base.emplace_back(0.085, 0.05, 0.95);
    base_d.push_back(randomDescriptor(rng));
  }
  /// Frame k: everything static where it is (the box only from frame 2 on: it was placed while learning was on);
  /// the arm's features along a link turned by 0.3 k rad.
  std::pair<vision::FeatureSet, collision::DepthImage> frame(int k) {
    collision::DepthImage d = tableDepth();
    vision::FeatureSet f;
    auto all = [&](const std::vector<Eigen::Vector3d>& points, const std::vector<std::vector<float>>& ds) {
      for (std::size_t i = 0; i < points.size(); ++i) addFeature(f, put(d, points[i]), ds[i]);
    };
    if (k >= 2) all(box, box_d);
    all(table, table_d);
    all(base, base_d);
    const double a = 0.3 * k;
    for (std::size_t i = 0; i < arm_d.size(); ++i) {
      const double r = 0.02 + 0.008 * static_cast<double>(i);
      addFeature(f, put(d, Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.97)), arm_d[i]);
    }
    return {f, d};
  }
  /// The body point beside the box, on the arm's top (3 cm above the table), with depth around it.
  Eigen::Vector2d contact(collision::DepthImage& d, double y) { return put(d, Eigen::Vector3d(0.09, y, 0.97), 3); }
};

collision::ContactGeometry learnt(Session& s, int frames = 13) {
  collision::ContactGeometryLearner learner;
  for (int k = 0; k < frames; ++k) {
    auto [f, d] = s.frame(k);
    EXPECT_EQ(learner.addFrame(f, d), "");
    if (k % 3 == 2) {  // the first contact, frame 2, is the reference
      EXPECT_EQ(learner.addContact(s.contact(d, -0.01 + 0.002 * k), d), "");
    }
  }
  std::string why;
  auto g = learner.finish(&why);
  EXPECT_TRUE(g) << why;
  return g ? *g : collision::ContactGeometry();
}

std::string temporaryPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vcl_contact_geometry_" + name + ".yml")).string();
}

}  // namespace

TEST(ContactGeometryLearner, TheObstacleIsWhatStoodStillAboveTheTableNearTheContacts) {
  Session s;
  const collision::ContactGeometry g = learnt(s);
  // The box's 20 features: not the table's (on the plane), the arm's (moving), the base's (another group, far) or
  // the stray one's (nearer, but alone).
  ASSERT_EQ(g.obstacle.size(), s.box.size());
  for (std::size_t i = 0; i < g.obstacle.size(); ++i) {
    EXPECT_LT((g.obstacle[i].point - s.box[i]).norm(), 1e-6) << i;
    EXPECT_EQ(std::vector<float>(g.obstacle[i].descriptor.begin(), g.obstacle[i].descriptor.end()), s.box_d[i]);
  }
  EXPECT_EQ(g.locus.size(), 4u);
  EXPECT_NEAR(g.locus[0].z(), 0.97, 1e-6);
  EXPECT_EQ(g.learning_frames, 11);  // frames 2 to 12
  EXPECT_NEAR(g.table.offset, kTable, 1e-6);
  EXPECT_FALSE(g.empty());
}

TEST(ContactGeometryLearner, ASessionWithoutContactOrTooShortAfterItLearnsNothingAndSaysWhy) {
  Session s;
  collision::ContactGeometryLearner learner;
  for (int k = 0; k < 13; ++k) {
    auto [f, d] = s.frame(k);
    learner.addFrame(f, d);
  }
  std::string why;
  EXPECT_FALSE(learner.finish(&why));
  EXPECT_NE(why.find("no blocked posture"), std::string::npos) << why;
  EXPECT_FALSE(learner.started());  // the session is over
  for (int k = 2; k < 7; ++k) {
    auto [f, d] = s.frame(k);
    learner.addFrame(f, d);
    if (k == 2) {
      EXPECT_EQ(learner.addContact(s.contact(d, 0.0), d), "");
    }
  }
  EXPECT_FALSE(learner.finish(&why));
  EXPECT_NE(why.find("5 frame(s) since the first contact, fewer than min_frames = 10"), std::string::npos) << why;
}

TEST(ContactGeometryLearner, AContactWithoutDepthOrOnTheTableIsNotAdded) {
  Session s;
  collision::ContactGeometryLearner learner;
  auto [f, d] = s.frame(0);
  EXPECT_NE(learner.addContact(Eigen::Vector2d(10, 10), d).find("no frame"), std::string::npos);
  learner.addFrame(f, d);
  EXPECT_NE(learner.addContact(Eigen::Vector2d(10, 10), d).find("on the table"), std::string::npos);
  d.depth_m.assign(d.depth_m.size(), std::nanf(""));
  EXPECT_NE(learner.addContact(Eigen::Vector2d(10, 10), d).find("no valid depth"), std::string::npos);
  EXPECT_NE(learner.addContact(Eigen::Vector2d(std::nan(""), 10), d).find("not finite"), std::string::npos);
  EXPECT_NE(learner.addFrame(f, collision::DepthImage()).find("empty"), std::string::npos);
  EXPECT_EQ(learner.contacts(), 0u);
}

TEST(ContactGeometryLearner, RefusesAConfigOutOfRangeNamingTheField) {
  collision::ContactLearningConfig c;
  c.static_fraction = 1.5;
  try {
    collision::ContactGeometryLearner learner(c);
    ADD_FAILURE();
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.geometric.static_fraction");
  }
}

TEST(ContactGeometryFile, RoundTripsBitForBit) {
  Session s;
  const collision::ContactGeometry g = learnt(s);
  const std::string path = temporaryPath("round_trip");
  g.save(path);
  const collision::ContactGeometry back = collision::ContactGeometry::load(path);
  EXPECT_NE(back.revision, g.revision);
  EXPECT_EQ(back.table.normal, g.table.normal);
  EXPECT_EQ(back.table.offset, g.table.offset);
  EXPECT_EQ(back.learning_frames, g.learning_frames);
  ASSERT_EQ(back.obstacle.size(), g.obstacle.size());
  for (std::size_t i = 0; i < g.obstacle.size(); ++i) {
    EXPECT_EQ(back.obstacle[i].point, g.obstacle[i].point);
    EXPECT_EQ(back.obstacle[i].pixel, g.obstacle[i].pixel);
    EXPECT_EQ(back.obstacle[i].size, g.obstacle[i].size);
    EXPECT_EQ(back.obstacle[i].descriptor, g.obstacle[i].descriptor);
  }
  ASSERT_EQ(back.locus.size(), g.locus.size());
  for (std::size_t i = 0; i < g.locus.size(); ++i) EXPECT_EQ(back.locus[i], g.locus[i]);
  std::filesystem::remove(path);
}

TEST(ContactGeometryFile, ACorruptFileIsRefusedAndLeftAsItIs) {
  Session s;
  const std::string path = temporaryPath("corrupt");
  learnt(s).save(path);
  std::stringstream bytes;
  bytes << std::ifstream(path).rdbuf();
  std::string text = bytes.str();
  const std::size_t at = text.find("locus_count: 4");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "locus_count: 5");
  std::ofstream(path) << text;
  try {
    collision::ContactGeometry::load(path);
    ADD_FAILURE() << "loaded a corrupt file";
  } catch (const collision::ContactGeometryFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("locus"), std::string::npos) << e.what();
  }
  std::stringstream after;
  after << std::ifstream(path).rdbuf();
  EXPECT_EQ(after.str(), text);
  // A number edited in place: the checksum.
  text.replace(at, 14, "locus_count: 4");
  const std::size_t d = text.find("d: [");
  text[d + 4] = text[d + 4] == '1' ? '2' : '1';
  std::ofstream(path) << text;
  try {
    collision::ContactGeometry::load(path);
    ADD_FAILURE();
  } catch (const collision::ContactGeometryFileError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(collision::ContactGeometry::load(path), collision::ContactGeometryFileError);
}

TEST(ContactGeometryFile, AGeometryThatCouldNeverRecogniseIsRefused) {
  const auto refused = [](collision::ContactGeometry g, const std::string& what) {
    const std::string path = temporaryPath("unusable");
    g.save(path);
    try {
      collision::ContactGeometry::load(path);
      ADD_FAILURE() << "loaded; expected: " << what;
    } catch (const collision::ContactGeometryFileError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  };
  Session s;
  const collision::ContactGeometry g = learnt(s);
  collision::ContactGeometry few = g;
  few.obstacle.resize(2);
  refused(few, "obstacle_count 2: a pose needs 3 or more");
  collision::ContactGeometry no_locus = g;
  no_locus.locus.clear();
  refused(no_locus, "locus_count 0");
  collision::ContactGeometry below = g;
  below.table.offset = -1.0;
  refused(below, "the camera above the table");
}

TEST(ContactGeometryLearner, TheSamePosturePushedAgainAddsNoLocusPoint) {
  Session s;
  collision::ContactGeometryLearner learner;
  auto [f, d] = s.frame(2);
  learner.addFrame(f, d);
  const Eigen::Vector2d body = s.contact(d, 0.0);
  EXPECT_EQ(learner.addContact(body, d), "");
  EXPECT_EQ(learner.addContact(body, d), "");
  EXPECT_EQ(learner.contacts(), 1u);
}
