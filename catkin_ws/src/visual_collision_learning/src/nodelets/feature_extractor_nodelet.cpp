// SIFT exactly once per frame: every later consumer (body detector, collision learner) reads `features`.
#include "feature_conversions.h"
#include "param_reader.h"

#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/vision/sift_extractor.h"

#include <cv_bridge/cv_bridge.h>
#include <image_transport/image_transport.h>
#include <opencv2/imgproc.hpp>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>

#include <chrono>
#include <memory>
#include <mutex>

namespace visual_collision_learning {

class FeatureExtractorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void onImage(const sensor_msgs::ImageConstPtr& image);

  // Subscriptions
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Subscriber image_sub_;

  // Publications
  ros::Publisher features_pub_;

  // Processing state
  std::mutex mutex_;  // cv::SIFT is not re-entrant; frames are processed one at a time
  std::unique_ptr<vision::SiftExtractor> sift_;
};

void FeatureExtractorNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  vision::SiftParams params;
  std::string transport = "raw";
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    p.get("nfeatures", params.nfeatures);
    p.get("n_octave_layers", params.n_octave_layers);
    p.get("contrast_threshold", params.contrast_threshold);
    p.get("edge_threshold", params.edge_threshold);
    p.get("sigma", params.sigma);
    std::vector<double> roi;  // [x, y, width, height] px; empty = whole image
    p.get("roi", roi);
    if (!roi.empty()) {
      if (roi.size() != 4) throw ParamError(p.fullName("roi") + ": must be [x, y, width, height] or []");
      params.roi = cv::Rect(static_cast<int>(roi[0]), static_cast<int>(roi[1]), static_cast<int>(roi[2]),
                            static_cast<int>(roi[3]));
    }
    p.get("image_transport", transport);
    p.rejectUnknown();
    params.validate();
    sift_ = std::make_unique<vision::SiftExtractor>(params);
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  features_pub_ = nh.advertise<FeatureFrame>("features", 10);
  it_ = std::make_unique<image_transport::ImageTransport>(nh);
  // A queue of several frames: commands come in bursts, and a dropped frame breaks a before/after pair.
  image_sub_ = it_->subscribe("stereo/left/image_raw", 10, &FeatureExtractorNodelet::onImage, this,
                              image_transport::TransportHints(transport, ros::TransportHints(), pnh));
  NODELET_INFO("feature extractor ready: SIFT (contrast %.3f, %d layers) on %s", params.contrast_threshold,
               params.n_octave_layers, image_sub_.getTopic().c_str());
}

void FeatureExtractorNodelet::onImage(const sensor_msgs::ImageConstPtr& image) {
  cv_bridge::CvImageConstPtr cv;
  try {
    cv = cv_bridge::toCvShare(image);  // no copy for rgb8/bgr8/mono8
  } catch (const cv_bridge::Exception& e) {
    NODELET_ERROR_THROTTLE(1.0, "cannot convert image (%s): %s", image->encoding.c_str(), e.what());
    return;
  }
  FeatureFramePtr frame = boost::make_shared<FeatureFrame>();
  frame->header = image->header;
  frame->image_width = image->width;
  frame->image_height = image->height;
  const auto start = std::chrono::steady_clock::now();
  try {
    cv::Mat input = cv->image;
    if (image->encoding == sensor_msgs::image_encodings::BGR8) {
      // SiftExtractor takes RGB or grey; the grey conversion differs only in channel weights.
      cv::Mat rgb;
      cv::cvtColor(input, rgb, cv::COLOR_BGR2RGB);
      input = rgb;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    toMessage(sift_->extract(input, &frame->sift_ms), *frame);
  } catch (const std::exception& e) {
    NODELET_ERROR_THROTTLE(1.0, "SIFT failed on a %ux%u %s image: %s", image->width, image->height,
                           image->encoding.c_str(), e.what());
    return;
  }
  frame->processing_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  features_pub_.publish(FeatureFrameConstPtr(frame));
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::FeatureExtractorNodelet, nodelet::Nodelet)
