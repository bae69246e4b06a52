// SIFT exactly once per frame: every later consumer (body detector, collision learner) reads `features`.
// Several frames are SIFTed at once on a pool of workers; their features are published in the order the frames came.
#include "feature_conversions.h"
#include "image_transport_check.h"
#include "input_checks.h"
#include "latest_message.h"
#include "param_reader.h"

#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/vision/config_error.h"
#include "visual_collision_learning/vision/sift_worker_pool.h"

#include <cv_bridge/cv_bridge.h>
#include <image_transport/camera_common.h>
#include <image_transport/image_transport.h>
#include <opencv2/imgproc.hpp>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>

#include <chrono>
#include <memory>

namespace visual_collision_learning {

namespace {

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// What a frame's job carries to its result.
struct FrameContext {
  sensor_msgs::ImageConstPtr image;  // keeps alive the buffer that toCvShare's Mat points into
  cv_bridge::CvImageConstPtr cv;
  double conversion_ms;  // cv_bridge and colour order, in the image callback
};

}  // namespace

class FeatureExtractorNodelet : public nodelet::Nodelet {
 public:
  ~FeatureExtractorNodelet() override;

 private:
  void onInit() override;
  void onImage(const sensor_msgs::ImageConstPtr& image);
  /// On a pool worker, one frame at a time, in the order onImage submitted them.
  void onFeatures(vision::SiftResult&& result);

  // Subscriptions
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Subscriber image_sub_;
  std::unique_ptr<LatestMessage<sensor_msgs::CameraInfo>> info_;  // the size an image must have

  // Publications
  ros::Publisher features_pub_;

  // Processing state
  std::unique_ptr<vision::SiftWorkerPool> pool_;  // one cv::SIFT per worker: cv::SIFT is not re-entrant
  std::uint32_t workers_ = 1;
};

FeatureExtractorNodelet::~FeatureExtractorNodelet() {
  if (pool_) pool_->stop();  // wakes an image callback waiting for room in the pool
  image_sub_.shutdown();     // waits for a running image callback
  pool_.reset();             // joins the workers while the publisher their callback uses still exists
}

void FeatureExtractorNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();  // one image callback at a time: frames are submitted in arrival order
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  vision::SiftWorkerPoolConfig config;
  vision::SiftParams& params = config.sift;
  std::string transport = "raw";
  try {
    ParamReader p = ParamReader::fromNodeHandle(pnh);
    p.get("nfeatures", params.nfeatures);
    p.get("n_octave_layers", params.n_octave_layers);
    p.get("contrast_threshold", params.contrast_threshold);
    p.get("edge_threshold", params.edge_threshold);
    p.get("sigma", params.sigma);
    p.get("image_scale", params.image_scale);
    std::vector<double> roi;  // [x, y, width, height] px; empty = whole image
    p.get("roi", roi);
    if (!roi.empty()) {
      if (roi.size() != 4) throw ParamError(p.fullName("roi") + ": must be [x, y, width, height] or []");
      params.roi = cv::Rect(static_cast<int>(roi[0]), static_cast<int>(roi[1]), static_cast<int>(roi[2]),
                            static_cast<int>(roi[3]));
    }
    p.get("workers", config.workers);          // 0: the machine's cores
    p.get("max_pending", config.max_pending);  // 0: 2 * workers + 2
    p.get("image_transport", transport);
    checkImageTransport(nh, transport, p.fullName("image_transport"));
    p.rejectUnknown();
    config.validate();
  } catch (const vision::ConfigError& e) {
    // The core names a field sift.<key> or sift_pool.<key>; here it is this nodelet's parameter <key>.
    const std::string key = e.parameter().substr(e.parameter().find('.') + 1);
    NODELET_FATAL("invalid parameter %s: %s", pnh.resolveName(key).c_str(), e.what());
    throw;
  } catch (const std::exception& e) {
    NODELET_FATAL("invalid parameter %s", e.what());
    throw;
  }
  features_pub_ = nh.advertise<FeatureFrame>("features", 10);
  pool_ =
      std::make_unique<vision::SiftWorkerPool>(config, [this](vision::SiftResult&& r) { onFeatures(std::move(r)); });
  workers_ = static_cast<std::uint32_t>(pool_->workers());
  info_ = std::make_unique<LatestMessage<sensor_msgs::CameraInfo>>(nh, image_transport::getCameraInfoTopic(nh.resolveName("stereo/left/image_raw")));
  it_ = std::make_unique<image_transport::ImageTransport>(nh);
  // Commands come in bursts, and a dropped frame breaks a before/after pair: nothing is dropped while the pool's
  // max_pending frames, the one in the callback (waiting for room) and this queue of 10 hold the burst.
  // Resolved first: image_transport appends "/compressed" etc. after remapping, so a remapped camera topic would be lost.
  image_sub_ = it_->subscribe(nh.resolveName("stereo/left/image_raw"), 10, &FeatureExtractorNodelet::onImage, this,
                              image_transport::TransportHints(transport, ros::TransportHints(), pnh));
  NODELET_INFO(
      "feature extractor ready: SIFT (contrast %.3f, %d layers, image_scale %.2f) on %u workers, at most %d "
      "frames pending, on %s",
      params.contrast_threshold, params.n_octave_layers, params.image_scale, workers_, pool_->maxPending(),
      image_sub_.getTopic().c_str());
}

void FeatureExtractorNodelet::onImage(const sensor_msgs::ImageConstPtr& image) {
  const auto start = std::chrono::steady_clock::now();
  const sensor_msgs::CameraInfoConstPtr info = info_->get();
  const std::string problem = imageProblem(*image, info.get());
  if (!problem.empty()) {
    NODELET_ERROR_THROTTLE(1.0, "%s: %s refused: %s", getName().c_str(), image_sub_.getTopic().c_str(), problem.c_str());
    return;
  }
  cv_bridge::CvImageConstPtr cv;
  try {
    cv = cv_bridge::toCvShare(image);  // no copy for rgb8/bgr8/mono8
  } catch (const cv_bridge::Exception& e) {
    NODELET_ERROR_THROTTLE(1.0, "cannot convert image (%s): %s", image->encoding.c_str(), e.what());
    return;
  }
  cv::Mat input = cv->image;
  if (image->encoding == sensor_msgs::image_encodings::BGR8) {
    // SiftExtractor takes RGB or grey; the grey conversion differs only in channel weights.
    cv::Mat rgb;
    cv::cvtColor(input, rgb, cv::COLOR_BGR2RGB);
    input = rgb;
  }
  // Waits while the pool is full; false only when shutting down.
  pool_->submit(vision::SiftJob{input, FrameContext{image, cv, msSince(start)}});
}

void FeatureExtractorNodelet::onFeatures(vision::SiftResult&& result) {
  const auto start = std::chrono::steady_clock::now();
  const FrameContext& context = std::any_cast<const FrameContext&>(result.payload);
  const sensor_msgs::Image& image = *context.image;
  if (!result.ok()) {
    NODELET_ERROR_THROTTLE(1.0, "SIFT failed on a %ux%u %s image: %s", image.width, image.height,
                           image.encoding.c_str(), result.error.c_str());
    return;
  }
  FeatureFramePtr frame = boost::make_shared<FeatureFrame>();
  frame->header = image.header;
  frame->image_width = image.width;
  frame->image_height = image.height;
  toMessage(result.features, *frame);
  frame->sift_ms = result.sift_ms;
  frame->workers = workers_;
  frame->processing_ms = context.conversion_ms + result.total_ms + msSince(start);
  features_pub_.publish(FeatureFrameConstPtr(frame));
}

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::FeatureExtractorNodelet, nodelet::Nodelet)
