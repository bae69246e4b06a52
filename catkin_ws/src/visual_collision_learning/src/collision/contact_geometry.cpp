#include "visual_collision_learning/collision/contact_geometry.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "visual_collision_learning/common/atomic_file.h"
#include "visual_collision_learning/common/text_model_file.h"

namespace visual_collision_learning {
namespace collision {

namespace {

const char kHeaderComment[] =
    "# visual_collision_learning contact geometry (geometric recogniser): the table plane n . X + offset = 0, the "
    "obstacle's SIFT features in 3-D and the contact locus, in the camera optical frame of learning [m]; u, v, "
    "size in px; d: the SIFT descriptor";
const char kEntryPrefix[] = "  - {";
/// The locus: points closer than this are one [m]; at most this many (the recogniser is linear in them).
constexpr double kLocusDedupM = 0.0005;
constexpr std::size_t kMaxLocus = 5000;

void putVector(std::string& out, const Eigen::Vector3d& v) {
  out += '[';
  for (int i = 0; i < 3; ++i) {
    if (i > 0) out += ", ";
    appendNumber(out, v[i]);
  }
  out += ']';
}

Eigen::Vector3d vector3(TextLineReader& r) {
  r.expect("[");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (i > 0) r.expect(", ");
    v[i] = r.number<double>();
  }
  r.expect("]");
  return v;
}

float descriptorDistance(const float* a, const float* b) {
  float s = 0.0f;
  for (int k = 0; k < vision::kDescriptorSize; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s);
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

std::uint64_t ContactGeometry::nextRevision() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

void ContactLearningConfig::validate() const {
  if (table_stride_px < 1 || table_stride_px > 64) {
    throw ConfigError("collision.geometric.table_stride_px", mustBe("in [1, 64]", table_stride_px));
  }
  if (!(table_tolerance_m > 0.0 && table_tolerance_m <= 0.1)) {
    throw ConfigError("collision.geometric.table_tolerance_m", mustBe("in (0, 0.1]", table_tolerance_m));
  }
  if (!(min_height_m > 0.0 && min_height_m <= 1.0)) {
    throw ConfigError("collision.geometric.min_height_m", mustBe("in (0, 1]", min_height_m));
  }
  if (!(static_px > 0.0 && static_px <= 10.0)) {
    throw ConfigError("collision.geometric.static_px", mustBe("in (0, 10]", static_px));
  }
  if (!(static_distance > 0.0 && static_distance <= 1e4)) {
    throw ConfigError("collision.geometric.static_distance", mustBe("in (0, 1e4]", static_distance));
  }
  if (!(static_fraction > 0.0 && static_fraction <= 1.0)) {
    throw ConfigError("collision.geometric.static_fraction", mustBe("in (0, 1]", static_fraction));
  }
  if (!(cluster_link_m > 0.0 && cluster_link_m <= 1.0)) {
    throw ConfigError("collision.geometric.cluster_link_m", mustBe("in (0, 1]", cluster_link_m));
  }
  if (min_features < 3 || min_features > 100000) {
    throw ConfigError("collision.geometric.min_features", mustBe("in [3, 100000]", min_features));
  }
  if (min_frames < 2 || min_frames > 1000000) {
    throw ConfigError("collision.geometric.min_frames", mustBe("in [2, 1000000]", min_frames));
  }
  if (body_depth_radius_px < 0 || body_depth_radius_px > 10) {
    throw ConfigError("collision.geometric.body_depth_radius_px", mustBe("in [0, 10]", body_depth_radius_px));
  }
}

ContactGeometryLearner::ContactGeometryLearner(const ContactLearningConfig& config) : config_(config) {
  config_.validate();
}

std::string ContactGeometryLearner::addFrame(const vision::FeatureSet& frame, const DepthImage& depth) {
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument("ContactGeometryLearner::addFrame: " + bad);
  const std::string bad_depth = depth.validationError();
  if (!bad_depth.empty()) return bad_depth;
  if (frames_ == 0) {  // no reference yet: the frame waits for a contact
    latest_.keypoints = frame.keypoints;
    latest_.descriptors = frame.descriptors.clone();
    return "";
  }
  // Which reference keypoints are still there: a keypoint within static_px with a descriptor within
  // static_distance. The frame's keypoints by row, so that each lookup is a short range.
  std::vector<int> order(frame.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return frame.keypoints[static_cast<std::size_t>(a)].y < frame.keypoints[static_cast<std::size_t>(b)].y;
  });
  std::vector<float> ys(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) ys[i] = frame.keypoints[static_cast<std::size_t>(order[i])].y;
  const float r = static_cast<float>(config_.static_px);
  for (std::size_t j = 0; j < reference_.size(); ++j) {
    const vision::Keypoint& k = reference_.keypoints[j];
    const auto first = std::lower_bound(ys.begin(), ys.end(), k.y - r);
    for (auto it = first; it != ys.end() && *it <= k.y + r; ++it) {
      const int i = order[static_cast<std::size_t>(it - ys.begin())];
      const vision::Keypoint& c = frame.keypoints[static_cast<std::size_t>(i)];
      if (std::hypot(c.x - k.x, c.y - k.y) > r) continue;
      if (descriptorDistance(reference_.descriptors.ptr<float>(static_cast<int>(j)), frame.descriptors.ptr<float>(i)) <=
          config_.static_distance) {
        ++seen_[j];
        break;
      }
    }
  }
  ++frames_;
  return "";
}

std::string ContactGeometryLearner::addContact(const Eigen::Vector2d& body_px, const DepthImage& depth) {
  if (!body_px.allFinite()) return "the body position is not finite";
  const std::string bad_depth = depth.validationError();
  if (!bad_depth.empty()) return bad_depth;
  if (frames_ == 0 && latest_.size() == 0) return "no frame of this session yet";
  const auto p = depth.pointAt(body_px.x(), body_px.y(), config_.body_depth_radius_px);
  if (!p) return "no valid depth at the body point";
  std::optional<Plane> table = table_;
  if (!table) table = fitTablePlane(depth, config_.table_stride_px, config_.table_tolerance_m, 1u);
  if (!table) return "no plane holds half of the depth image: no table to stand an obstacle on";
  if (table->height(*p) < config_.min_height_m) return "the body point lies on the table, not on the arm";
  if (frames_ == 0) {  // the first contact: its frame is the reference
    table_ = table;
    reference_ = std::move(latest_);
    latest_ = vision::FeatureSet();
    reference_points_.clear();
    for (const vision::Keypoint& k : reference_.keypoints) reference_points_.push_back(depth.pointAt(k.x, k.y));
    seen_.assign(reference_.size(), 0);
    frames_ = 1;
  }
  // Bounded: the same posture pushed again adds nothing, and a session keeps at most kMaxLocus points.
  for (const Eigen::Vector3d& l : locus_) {
    if ((l - *p).norm() < kLocusDedupM) return "";
  }
  if (locus_.size() >= kMaxLocus) return "the contact locus is full (" + std::to_string(kMaxLocus) + " points)";
  locus_.push_back(*p);
  return "";
}

std::optional<ContactGeometry> ContactGeometryLearner::finish(std::string* why) {
  std::ostringstream reason;
  std::optional<ContactGeometry> out;
  const auto end = [&]() {
    if (why) *why = reason.str();
    *this = ContactGeometryLearner(config_);
    return out;
  };
  if (locus_.empty()) {
    reason << "no blocked posture with depth at the body";
    return end();
  }
  if (frames_ < static_cast<std::size_t>(config_.min_frames)) {
    reason << frames_ << " frame(s) since the first contact, fewer than min_frames = " << config_.min_frames;
    return end();
  }
  // Static and above the table.
  std::vector<int> candidates;
  const double need = config_.static_fraction * static_cast<double>(frames_ - 1);
  for (std::size_t j = 0; j < reference_.size(); ++j) {
    if (static_cast<double>(seen_[j]) >= need && reference_points_[j] &&
        table_->height(*reference_points_[j]) >= config_.min_height_m) {
      candidates.push_back(static_cast<int>(j));
    }
  }
  if (candidates.empty()) {
    reason << "no feature stood still above the table through " << frames_ << " frames";
    return end();
  }
  // Connected groups; the obstacle is the one holding the feature nearest the locus.
  std::vector<int> parent(candidates.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t a = 0; a < candidates.size(); ++a) {
    for (std::size_t b = a + 1; b < candidates.size(); ++b) {
      if ((*reference_points_[static_cast<std::size_t>(candidates[a])] -
           *reference_points_[static_cast<std::size_t>(candidates[b])])
              .norm() <= config_.cluster_link_m) {
        parent[static_cast<std::size_t>(findRoot(parent, static_cast<int>(a)))] = findRoot(parent, static_cast<int>(b));
      }
    }
  }
  std::vector<int> group_size(candidates.size(), 0);
  for (std::size_t a = 0; a < candidates.size(); ++a) ++group_size[static_cast<std::size_t>(findRoot(parent, static_cast<int>(a)))];
  double nearest = std::numeric_limits<double>::infinity();
  int nearest_group = -1;
  for (std::size_t a = 0; a < candidates.size(); ++a) {
    if (group_size[static_cast<std::size_t>(findRoot(parent, static_cast<int>(a)))] < config_.min_features) continue;
    for (const Eigen::Vector3d& l : locus_) {
      const double d = (*reference_points_[static_cast<std::size_t>(candidates[a])] - l).norm();
      if (d < nearest) {
        nearest = d;
        nearest_group = findRoot(parent, static_cast<int>(a));
      }
    }
  }
  if (nearest_group < 0) {
    reason << "no group of " << config_.min_features << " or more of the " << candidates.size()
           << " features that stood still above the table";
    return end();
  }
  ContactGeometry g;
  g.table = *table_;
  g.locus = locus_;
  g.learning_frames = static_cast<int>(frames_);
  g.revision = ContactGeometry::nextRevision();
  for (std::size_t a = 0; a < candidates.size(); ++a) {
    if (findRoot(parent, static_cast<int>(a)) != nearest_group) continue;
    const auto j = static_cast<std::size_t>(candidates[a]);
    ObstacleFeature f;
    f.point = *reference_points_[j];
    f.pixel = Eigen::Vector2d(reference_.keypoints[j].x, reference_.keypoints[j].y);
    f.size = reference_.keypoints[j].size;
    const float* d = reference_.descriptors.ptr<float>(static_cast<int>(j));
    std::copy(d, d + vision::kDescriptorSize, f.descriptor.begin());
    g.obstacle.push_back(f);
  }
  reason << g.obstacle.size() << " obstacle feature(s) of " << candidates.size() << " static above the table (its "
         << "nearest group, " << nearest * 100.0 << " cm from the locus), " << g.locus.size() << " contact posture(s), "
         << frames_ << " frames";
  out = std::move(g);
  return end();
}

void ContactGeometry::save(const std::string& path) const {
  std::string out;
  out.reserve(600 + obstacle.size() * (150 + 12 * vision::kDescriptorSize) + locus.size() * 80);
  out += kHeaderComment;
  out += "\nformat: ";
  out += kContactGeometryFormat;
  out += "\nversion: " + std::to_string(kContactGeometryFormatVersion);
  out += "\ndescriptor_size: " + std::to_string(vision::kDescriptorSize);
  out += "\nlearning_frames: " + std::to_string(learning_frames);
  out += "\ntable: {normal: ";
  putVector(out, table.normal);
  out += ", offset: ";
  appendNumber(out, table.offset);
  out += "}\nobstacle_count: " + std::to_string(obstacle.size()) + "\nobstacle:\n";
  for (const ObstacleFeature& f : obstacle) {
    out += kEntryPrefix;
    out += "p: ";
    putVector(out, f.point);
    out += ", u: ";
    appendNumber(out, f.pixel.x());
    out += ", v: ";
    appendNumber(out, f.pixel.y());
    out += ", size: ";
    appendNumber(out, f.size);
    out += ", d: ";
    appendNumberList(out, f.descriptor.data(), f.descriptor.size());
    out += "}\n";
  }
  out += "locus_count: " + std::to_string(locus.size()) + "\nlocus:\n";
  for (const Eigen::Vector3d& p : locus) {
    out += kEntryPrefix;
    out += "p: ";
    putVector(out, p);
    out += "}\n";
  }
  appendChecksumLine(out);
  writeModelFile(path, out);
}

ContactGeometry ContactGeometry::load(const std::string& path) {
  const TextFileErrorFactory errors = textFileErrorOf<ContactGeometryFileError>(path);
  const std::string bytes = readTextModelFile(path, errors);
  TextFileLines lines(bytes, errors);
  // "count" entry lines, each read by entry().
  auto entries = [&](const char* list, long long count, const auto& entry) {
    {
      TextLineReader r = lines.reader(lines.take(std::string("the '") + list + "' line"));
      r.expect(list);
      r.end();
    }
    for (long long k = 0; k < count; ++k) {
      if (lines.hasNext() && !startsWith(lines.peek(), kEntryPrefix)) {
        throw ContactGeometryFileError(path, std::string("wrong ") + list + " count: " + std::to_string(k) +
                                                 " entry lines, the count is " + std::to_string(count));
      }
      TextLineReader r = lines.reader(lines.take(std::string(list) + " entry " + std::to_string(k + 1)));
      r.expect(kEntryPrefix);
      entry(r);
      r.expect("}");
      r.end();
    }
    if (lines.hasNext() && startsWith(lines.peek(), kEntryPrefix)) {
      throw ContactGeometryFileError(path, std::string("wrong ") + list + " count: more entry lines than " +
                                               std::to_string(count));
    }
  };

  lines.takeFormatLine("contact geometry", kContactGeometryFormat);
  lines.checkVersion(lines.takeKeyInteger("version: "), kContactGeometryFormatVersion);
  const long long width = lines.takeKeyInteger("descriptor_size: ");
  if (width != vision::kDescriptorSize) {
    throw ContactGeometryFileError(path, "descriptor size " + std::to_string(width) + ", expected " +
                                             std::to_string(vision::kDescriptorSize));
  }
  ContactGeometry g;
  const long long frames = lines.takeKeyInteger("learning_frames: ");
  if (frames < 0 || frames > std::numeric_limits<int>::max()) {
    throw ContactGeometryFileError(path, "learning_frames " + std::to_string(frames) + " is out of range");
  }
  g.learning_frames = static_cast<int>(frames);
  {
    TextLineReader r = lines.reader(lines.take("the 'table:' line"));
    r.expect("table: {normal: ");
    g.table.normal = vector3(r);
    r.expect(", offset: ");
    g.table.offset = r.number<double>();
    r.expect("}");
    r.end();
    if (std::abs(g.table.normal.norm() - 1.0) > 1e-6) {
      throw ContactGeometryFileError(path, "the table normal is not a unit vector");
    }
    if (!(g.table.offset > 0.0)) {
      throw ContactGeometryFileError(path, "the table offset must be > 0 (the camera above the table)");
    }
  }
  const long long n_obstacle = lines.takeKeyInteger("obstacle_count: ");
  if (n_obstacle < 3) {
    throw ContactGeometryFileError(path, "obstacle_count " + std::to_string(n_obstacle) + ": a pose needs 3 or more");
  }
  entries("obstacle:", n_obstacle, [&](TextLineReader& r) {
    ObstacleFeature f;
    r.expect("p: ");
    f.point = vector3(r);
    r.expect(", u: ");
    f.pixel.x() = r.number<double>();
    r.expect(", v: ");
    f.pixel.y() = r.number<double>();
    r.expect(", size: ");
    f.size = r.number<float>();
    r.expect(", d: ");
    r.numberList(f.descriptor.data(), f.descriptor.size());
    g.obstacle.push_back(f);
  });
  const long long n_locus = lines.takeKeyInteger("locus_count: ");
  if (n_locus < 1) throw ContactGeometryFileError(path, "locus_count " + std::to_string(n_locus) + ": no contact posture");
  if (n_locus > static_cast<long long>(kMaxLocus)) {
    throw ContactGeometryFileError(path, "locus_count " + std::to_string(n_locus) + ", more than the " +
                                             std::to_string(kMaxLocus) + " a learner keeps");
  }
  entries("locus:", n_locus, [&](TextLineReader& r) {
    r.expect("p: ");
    g.locus.push_back(vector3(r));
  });
  lines.takeChecksumLine();
  g.revision = nextRevision();
  return g;
}

}  // namespace collision
}  // namespace visual_collision_learning
