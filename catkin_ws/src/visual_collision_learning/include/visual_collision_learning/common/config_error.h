#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {

/// A configuration value is out of its allowed range. what() reads "<parameter>: <problem>", e.g.
/// "matching.ratio: must be in (0, 1], got 1.5"; parameter() gives the name alone. Shared by every
/// core module (sim, vision, jacobian), each of which re-exports it in its namespace.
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
  s << "must be " << range << ", got " << value;
  return s.str();
}

}  // namespace visual_collision_learning
