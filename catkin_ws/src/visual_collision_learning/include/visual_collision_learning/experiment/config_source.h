#pragma once

#include <map>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace experiment {

/// A phase's section of the experiment config (config/experiment.yaml), seen without ROS: the driver
/// nodelet adapts its parameter server to it, tests fill a MapConfigSource. Every value a phase uses is
/// required, so the paper's defaults live once, in the config.
class ConfigSource {
 public:
  virtual ~ConfigSource() = default;
  /// The section's full name, for messages (e.g. "/experiment_driver/body_acquisition").
  virtual std::string name() const = 0;
  virtual bool has(const std::string& key) const = 0;
  /// @throws ConfigError naming "<name>/<key>" when it is missing or not a number (or a list of them).
  virtual std::vector<double> numbers(const std::string& key) = 0;

  /// @throws ConfigError when missing, not a number, or a list.
  double number(const std::string& key);
  /// @throws ConfigError when missing or not an integer within [lo, hi].
  int integer(const std::string& key, int lo, int hi);
  /// A yes/no value: true or false (the driver's parameter server), or 1 or 0.
  /// @throws ConfigError when missing or neither.
  virtual bool flag(const std::string& key) { return integer(key, 0, 1) != 0; }
  /// A list of exactly `n` numbers. @throws ConfigError otherwise.
  std::vector<double> numbers(const std::string& key, std::size_t n);
  std::string fullName(const std::string& key) const { return name() + "/" + key; }
};

/// A ConfigSource over a map, for tests and in-process runs.
class MapConfigSource : public ConfigSource {
 public:
  explicit MapConfigSource(std::string name, std::map<std::string, std::vector<double>> values = {})
      : name_(std::move(name)), values_(std::move(values)) {}
  std::string name() const override { return name_; }
  bool has(const std::string& key) const override { return values_.count(key) > 0; }
  std::vector<double> numbers(const std::string& key) override;
  using ConfigSource::numbers;
  void set(const std::string& key, std::vector<double> value) { values_[key] = std::move(value); }

 private:
  std::string name_;
  std::map<std::string, std::vector<double>> values_;
};

}  // namespace experiment
}  // namespace visual_collision_learning
