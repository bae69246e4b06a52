#pragma once
// dynamic_reconfigure over a nodelet's own YAML parameters. rqt_reconfigure shows them under <nodelet>/live; a change
// is written to the private parameter it names ("matching__ratio" is ~matching/ratio) and the nodelet reads its
// config again with the reader it used at load, so a live value passes the YAML's validation or is refused: then the
// reason is logged and the old values stay, on the parameter server and in rqt_reconfigure.
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace visual_collision_learning {

/// "matching__ratio" -> "matching/ratio": a .cfg name is an identifier, a YAML key a path.
inline std::string nestedParamName(std::string name) {
  for (std::string::size_type k; (k = name.find("__")) != std::string::npos;) name.replace(k, 2, "/");
  return name;
}

template <class ConfigT>
class LiveParams {
 public:
  /// Re-reads the private parameters and applies them; throws (ParamError, ConfigError) naming a bad value.
  using Reload = std::function<void()>;

  LiveParams(const ros::NodeHandle& private_nh, Reload reload)
      : pnh_(private_nh), live_nh_(private_nh, "live"), reload_(std::move(reload)) {
    // Start from the YAML's values, not the .cfg's defaults: the server reads its parameters at construction.
    for (const auto& d : ConfigT::__getParamDescriptions__()) {
      XmlRpc::XmlRpcValue value;
      if (pnh_.getParam(nestedParamName(d->name), value)) live_nh_.setParam(d->name, value);
    }
    server_ = std::make_unique<dynamic_reconfigure::Server<ConfigT>>(mutex_, live_nh_);
    server_->setCallback([this](ConfigT& config, std::uint32_t) { onChange(config); });
  }

 private:
  void onChange(ConfigT& config) {
    if (!started_) {  // the server's first call, with the values just copied from the YAML
      started_ = true;
      last_ = config;
      last_values_ = values(config);
      warnClamped();
      return;
    }
    const std::map<std::string, XmlRpc::XmlRpcValue> now = values(config);
    // Only what changed reaches the nodelet: a value the sliders clamped, or a .cfg default for a key the YAML lacks,
    // stays out until someone moves it.
    for (const auto& [name, value] : now) {
      if (value.toXml() != last_values_.at(name).toXml()) pnh_.setParam(nestedParamName(name), value);
    }
    try {
      reload_();
      last_ = config;
      last_values_ = now;
      ROS_INFO("%s: live parameters applied", live_nh_.getNamespace().c_str());
    } catch (const std::exception& e) {
      ROS_ERROR("%s: refused (%s); the old values stay", live_nh_.getNamespace().c_str(), e.what());
      for (const auto& [name, value] : last_values_) pnh_.setParam(nestedParamName(name), value);
      config = last_;
    }
  }

  /// Each .cfg parameter of `config` by its flat name, as the parameter server would hold it.
  std::map<std::string, XmlRpc::XmlRpcValue> values(const ConfigT& config) const {
    config.__toServer__(live_nh_);
    std::map<std::string, XmlRpc::XmlRpcValue> out;
    for (const auto& d : ConfigT::__getParamDescriptions__()) live_nh_.getParam(d->name, out[d->name]);
    return out;
  }

  /// Says where the live value is not the nodelet's (the YAML's value lies outside the .cfg's range, or is absent).
  void warnClamped() const {
    for (const auto& [name, value] : last_values_) {
      XmlRpc::XmlRpcValue yaml;
      if (!pnh_.getParam(nestedParamName(name), yaml) || yaml.toXml() != value.toXml()) {
        ROS_WARN("%s: %s shows %s, the nodelet uses %s (outside the live range, or not in the YAML)",
                 live_nh_.getNamespace().c_str(), name.c_str(), value.toXml().c_str(), yaml.toXml().c_str());
      }
    }
  }

  ros::NodeHandle pnh_, live_nh_;
  Reload reload_;
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ConfigT>> server_;
  ConfigT last_;
  std::map<std::string, XmlRpc::XmlRpcValue> last_values_;
  bool started_ = false;
};

}  // namespace visual_collision_learning
