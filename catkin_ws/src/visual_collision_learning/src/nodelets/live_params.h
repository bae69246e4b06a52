#pragma once
// dynamic_reconfigure over a nodelet's own YAML parameters. rqt_reconfigure shows them under <nodelet>/live; a change
// is written to the private parameter it names ("matching__ratio" is ~matching/ratio) and the nodelet reads its
// config again with the reader it used at load, so a live value passes the YAML's validation or is refused: then the
// reason is logged and the old values stay, on the parameter server and in rqt_reconfigure.
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>

#include <functional>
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
    copy(pnh_, live_nh_, false);  // start from the YAML's values, not the .cfg's defaults
    server_ = std::make_unique<dynamic_reconfigure::Server<ConfigT>>(mutex_, live_nh_);
    server_->setCallback([this](ConfigT& config, std::uint32_t) { onChange(config); });
  }

 private:
  void onChange(ConfigT& config) {
    if (!started_) {  // the server's first call, with the values just copied from the YAML
      started_ = true;
      last_ = config;
      return;
    }
    config.__toServer__(live_nh_);
    copy(live_nh_, pnh_, true);
    try {
      reload_();
      last_ = config;
      ROS_INFO("%s: live parameters applied", live_nh_.getNamespace().c_str());
    } catch (const std::exception& e) {
      ROS_ERROR("%s: refused (%s); the old values stay", live_nh_.getNamespace().c_str(), e.what());
      config = last_;
      config.__toServer__(live_nh_);
      copy(live_nh_, pnh_, true);
    }
  }

  /// Each .cfg parameter from `from` to `to`, flat names on the live side, nested ones on the nodelet's.
  void copy(const ros::NodeHandle& from, const ros::NodeHandle& to, bool to_nested) const {
    for (const auto& d : ConfigT::__getParamDescriptions__()) {
      const std::string flat = d->name, nested = nestedParamName(d->name);
      XmlRpc::XmlRpcValue value;
      if (from.getParam(to_nested ? flat : nested, value)) to.setParam(to_nested ? nested : flat, value);
    }
  }

  ros::NodeHandle pnh_, live_nh_;
  Reload reload_;
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ConfigT>> server_;
  ConfigT last_;
  bool started_ = false;
};

}  // namespace visual_collision_learning
