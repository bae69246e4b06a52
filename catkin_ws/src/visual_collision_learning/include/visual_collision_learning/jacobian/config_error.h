#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace jacobian {

/// A Jacobian-grid parameter is out of its allowed range. what() reads "<parameter>: <problem>", e.g.
/// "jacobian_grid.n1: must be >= 2, got 1"; parameter() gives the name alone.
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(const std::string& parameter, const std::string& problem)
      : std::invalid_argument(parameter + ": " + problem), parameter_(parameter) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

/// "must be <range>, got <value>": the problem text of a ConfigError.
template <typename T>
std::string mustBe(const std::string& range, T value) {
  std::ostringstream s;
  s.precision(17);
  s << "must be " << range << ", got " << value;
  return s.str();
}

}  // namespace jacobian
}  // namespace visual_collision_learning
