#include "visual_collision_learning/collision/observed_body_motion.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace visual_collision_learning {
namespace collision {

namespace {

/// Median of values (not empty): the mean of the two middle ones for an even count.
double median(std::vector<double>& values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

/// The displacements of the matches whose before-keypoint lies within radius_px of x_t, after the checks common to
/// both functions.
std::vector<Eigen::Vector2d> displacementsNear(const char* caller, const vision::FeatureSet& before,
                                               const vision::FeatureSet& after, const vision::MatchResult& matches,
                                               const Eigen::Vector2d& x_t, double radius_px) {
  if (!(radius_px > 0.0)) throw std::invalid_argument(std::string(caller) + ": radius_px must be > 0");
  if (!x_t.allFinite()) throw std::invalid_argument(std::string(caller) + ": x(t) is not finite");
  const double r2 = radius_px * radius_px;
  std::vector<Eigen::Vector2d> v;
  for (const vision::Match& m : matches.matches) {
    if (m.before < 0 || static_cast<std::size_t>(m.before) >= before.size() || m.after < 0 ||
        static_cast<std::size_t>(m.after) >= after.size()) {
      std::ostringstream s;
      s << caller << ": match " << m.before << " -> " << m.after << " is outside the frames (" << before.size()
        << " and " << after.size() << " keypoints)";
      throw std::invalid_argument(s.str());
    }
    const vision::Keypoint& b = before.keypoints[static_cast<std::size_t>(m.before)];
    const vision::Keypoint& a = after.keypoints[static_cast<std::size_t>(m.after)];
    const Eigen::Vector2d p(b.x, b.y);
    if ((p - x_t).squaredNorm() > r2) continue;
    v.emplace_back(static_cast<double>(a.x) - b.x, static_cast<double>(a.y) - b.y);
  }
  return v;
}

BodyMotion medianMotion(const std::vector<Eigen::Vector2d>& v, int min_matches, const std::string& what) {
  BodyMotion motion;
  motion.count = static_cast<int>(v.size());
  if (motion.count < min_matches) {
    std::ostringstream s;
    s << motion.count << " " << what << ", fewer than " << min_matches;
    motion.reason = s.str();
    return motion;
  }
  std::vector<double> x, y;
  for (const Eigen::Vector2d& d : v) {
    x.push_back(d.x());
    y.push_back(d.y());
  }
  motion.valid = true;
  motion.displacement_px = Eigen::Vector2d(median(x), median(y));
  return motion;
}

}  // namespace

BodyMotion observedBodyMotion(const vision::FeatureSet& before, const vision::FeatureSet& after,
                              const vision::MatchResult& matches, const Eigen::Vector2d& x_t, double radius_px,
                              int min_matches) {
  if (min_matches < 1) throw std::invalid_argument("observedBodyMotion: min_matches must be >= 1");
  const std::vector<Eigen::Vector2d> v =
      displacementsNear("observedBodyMotion", before, after, matches, x_t, radius_px);
  std::ostringstream what;
  what << "matches within " << radius_px << " px of x(t)";
  return medianMotion(v, min_matches, what.str());
}

BodyMotion bodyMotionAsPredicted(const vision::FeatureSet& before, const vision::FeatureSet& after,
                                 const vision::MatchResult& matches, const Eigen::Vector2d& x_t, double radius_px,
                                 const Eigen::Vector2d& expected_motion_px, double tolerance_px, int min_matches) {
  if (min_matches < 1) throw std::invalid_argument("bodyMotionAsPredicted: min_matches must be >= 1");
  if (!(tolerance_px >= 0.0)) throw std::invalid_argument("bodyMotionAsPredicted: tolerance_px must be >= 0");
  if (!expected_motion_px.allFinite()) {
    throw std::invalid_argument("bodyMotionAsPredicted: the expected motion is not finite");
  }
  std::vector<Eigen::Vector2d> v = displacementsNear("bodyMotionAsPredicted", before, after, matches, x_t, radius_px);
  const double t2 = tolerance_px * tolerance_px;
  v.erase(std::remove_if(v.begin(), v.end(),
                         [&](const Eigen::Vector2d& d) { return (d - expected_motion_px).squaredNorm() > t2; }),
          v.end());
  std::ostringstream what;
  what << "matches within " << radius_px << " px of x(t) moved as predicted";
  return medianMotion(v, min_matches, what.str());
}

}  // namespace collision
}  // namespace visual_collision_learning
