// Housekeeping for a long-running nodelet manager: every `period` seconds the free pages of the process's malloc
// arenas go back to the system (common/heap_trim.h says why). One per manager; it touches no topic. The service
// ~trim does it at once and answers with the resident memory before and after (and how many periodic trims ran):
// make soak samples the manager's
// memory right after it, so that a sample says what the manager holds, not how long ago the last trim was.
#include "param_reader.h"

#include "visual_collision_learning/common/heap_trim.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace visual_collision_learning {

class HeapTrimNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    double period = 5.0;
    try {
      ParamReader p = ParamReader::fromNodeHandle(getPrivateNodeHandle());
      p.get("period", period);
      p.rejectUnknown();
      if (!std::isfinite(period) || period <= 0.0) {
        throw ParamError(p.fullName("period") + ": must be > 0 [s], got " + std::to_string(period));
      }
    } catch (const std::exception& e) {
      NODELET_FATAL("invalid parameter %s", e.what());
      throw;
    }
    timer_ = getNodeHandle().createSteadyTimer(ros::WallDuration(period), [this](const ros::SteadyTimerEvent&) {
      const std::string done = trim();  // not inside the macro: it evaluates its arguments only at debug level
      ++periodic_trims_;
      NODELET_DEBUG("heap trimmed: %s", done.c_str());
    });
    trim_srv_ = getPrivateNodeHandle().advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "trim", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
          response.message = trim() + " (" + std::to_string(periodic_trims_) + " periodic trims so far)";
          response.success = true;
          return true;
        });
    NODELET_INFO("heap trim every %.1f s (resident now %.1f MB)", period, residentBytes() / 1048576.0);
  }

  /// "resident B -> A kB" (the service's answer: kB as /proc/PID/status says VmRSS). The timer and the service
  /// both run on the nodelet's single-threaded callback queue: no lock.
  std::string trim() {
    const std::size_t before = residentBytes();
    releaseFreeHeap();
    const std::size_t after = residentBytes();
    char text[64];
    std::snprintf(text, sizeof(text), "resident %zu -> %zu kB", before / 1024, after / 1024);
    return text;
  }

  std::size_t periodic_trims_ = 0;
  ros::SteadyTimer timer_;
  ros::ServiceServer trim_srv_;
};

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::HeapTrimNodelet, nodelet::Nodelet)
