#include "visual_collision_learning/experiment/config_source.h"

#include "visual_collision_learning/common/config_error.h"

#include <cmath>

namespace visual_collision_learning {
namespace experiment {

double ConfigSource::number(const std::string& key) {
  const std::vector<double> v = numbers(key);
  if (v.size() != 1) throw ConfigError(fullName(key), "must be a single number, got a list of " + std::to_string(v.size()));
  if (!std::isfinite(v[0])) throw ConfigError(fullName(key), mustBe("finite", v[0]));
  return v[0];
}

int ConfigSource::integer(const std::string& key, int lo, int hi) {
  const double v = number(key);
  if (v != std::floor(v) || v < lo || v > hi) {
    throw ConfigError(fullName(key), mustBe("an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", v));
  }
  return static_cast<int>(v);
}

std::vector<double> ConfigSource::numbers(const std::string& key, std::size_t n) {
  std::vector<double> v = numbers(key);
  if (v.size() != n) {
    throw ConfigError(fullName(key), "must be a list of " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  }
  for (double x : v) {
    if (!std::isfinite(x)) throw ConfigError(fullName(key), mustBe("finite", x));
  }
  return v;
}

std::vector<double> MapConfigSource::numbers(const std::string& key) {
  auto it = values_.find(key);
  if (it == values_.end()) throw ConfigError(fullName(key), "required, but missing");
  return it->second;
}

}  // namespace experiment
}  // namespace visual_collision_learning
