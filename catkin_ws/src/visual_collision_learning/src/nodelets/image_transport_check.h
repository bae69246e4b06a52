#pragma once

#include "param_reader.h"  // ParamError

#include <image_transport/image_transport.h>

#include <algorithm>
#include <string>
#include <vector>

namespace visual_collision_learning {

/// Throws a ParamError naming `transport_param` when `transport` (a nodelet's `image_transport` parameter) has no
/// plugin installed, with the ones that are and the way round: Debian 12 packages the raw transport only, and a JPEG
/// or PNG camera goes through the CompressedImageDecoder nodelet instead. Call it before subscribing to anything:
/// a nodelet whose image_transport subscription throws out of onInit took Debian's manager down with it (SIGSEGV).
inline void checkImageTransport(const ros::NodeHandle& nh, const std::string& transport,
                                const std::string& transport_param) {
  const std::vector<std::string> loadable = image_transport::ImageTransport(nh).getLoadableTransports();
  if (std::find(loadable.begin(), loadable.end(), "image_transport/" + transport) != loadable.end()) return;
  std::string names;
  for (const std::string& name : loadable) names += (names.empty() ? "" : ", ") + name.substr(name.find('/') + 1);
  throw ParamError(transport_param + ": the image transport '" + transport + "' is not installed (installed: " + names +
                   "); for a camera that streams JPEG or PNG (sensor_msgs/CompressedImage) without that plugin, "
                   "decode it with the CompressedImageDecoder nodelet (real_arm.launch camera_compressed:=true)");
}

}  // namespace visual_collision_learning
