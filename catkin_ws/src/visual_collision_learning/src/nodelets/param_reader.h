#pragma once

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <Eigen/Core>

#include <array>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace visual_collision_learning {

/// A parameter is missing, of the wrong type or unknown; what() names it with its full ROS name.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads one struct of parameters, remembering which keys were read so that a misspelt key (an unknown
/// key) is an error instead of a silently ignored value.
class ParamReader {
 public:
  /// `value` must be a struct; `name` is its resolved ROS name, for messages.
  ParamReader(const XmlRpc::XmlRpcValue& value, std::string name);
  /// Reads the private namespace of `nh` (empty if it has no parameters).
  static ParamReader fromNodeHandle(const ros::NodeHandle& nh);

  bool has(const std::string& key) const;
  /// Each get* leaves `out` unchanged when the key is absent (the default stays).
  void get(const std::string& key, double& out);
  void get(const std::string& key, int& out);
  void get(const std::string& key, bool& out);
  void get(const std::string& key, std::string& out);
  void get(const std::string& key, std::uint32_t& out);
  void get(const std::string& key, std::array<double, 2>& out);
  void get(const std::string& key, Eigen::Vector3d& out);
  void get(const std::string& key, std::vector<double>& out);
  void get(const std::string& key, std::vector<std::string>& out);
  ParamReader child(const std::string& key);
  std::vector<ParamReader> list(const std::string& key);
  /// Marks keys that another component reads (nodelet-level parameters), so they are not "unknown".
  void ignore(const std::string& key) { read_.insert(key); }

  /// Throws ParamError listing keys that were present but never read.
  void rejectUnknown() const;
  std::string fullName(const std::string& key) const { return name_ + "/" + key; }
  const std::string& name() const { return name_; }

 private:
  static double toDouble(const XmlRpc::XmlRpcValue& v, const std::string& name);
  XmlRpc::XmlRpcValue value_;
  std::string name_;
  std::set<std::string> read_;
};

}  // namespace visual_collision_learning
