#include "visual_collision_learning/planning/reach_drawing.h"

#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace visual_collision_learning {
namespace planning {

namespace {

cv::Point pixel(const Eigen::Vector2d& p) { return {cvRound(p.x()), cvRound(p.y())}; }

const cv::Scalar kGreen(0, 200, 0), kBlack(0, 0, 0), kRed(230, 0, 0), kGrid(170, 170, 170);

}  // namespace

cv::Mat drawReach(const cv::Mat& rgb, const GridPlanner& planner, const ReachDrawing& drawing) {
  if (rgb.empty() || rgb.type() != CV_8UC3) throw std::invalid_argument("drawReach: needs a non-empty CV_8UC3 image");
  cv::Mat out = rgb.clone();
  const ImageGrid& g = planner.grid();
  const Eigen::Vector2d size = g.cellSize();
  for (int i = 0; i <= g.m1; ++i) {
    const double x = g.x_min + i * size.x();
    cv::line(out, pixel({x, g.y_min}), pixel({x, g.y_max}), kGrid, 1, cv::LINE_AA);
  }
  for (int j = 0; j <= g.m2; ++j) {
    const double y = g.y_min + j * size.y();
    cv::line(out, pixel({g.x_min, y}), pixel({g.x_max, y}), kGrid, 1, cv::LINE_AA);
  }
  // A blocked transition: a bar on the edge between the cell and the neighbour it could not reach.
  for (const auto& [cell, action] : planner.blockedTransitions()) {
    const Eigen::Vector2d c = g.centre(cell), h = 0.5 * size;
    Eigen::Vector2d a = c, b = c;
    switch (action) {
      case Action::kUp: a = c + Eigen::Vector2d(-h.x(), -h.y()); b = c + Eigen::Vector2d(h.x(), -h.y()); break;
      case Action::kDown: a = c + Eigen::Vector2d(-h.x(), h.y()); b = c + Eigen::Vector2d(h.x(), h.y()); break;
      case Action::kLeft: a = c + Eigen::Vector2d(-h.x(), -h.y()); b = c + Eigen::Vector2d(-h.x(), h.y()); break;
      case Action::kRight: a = c + Eigen::Vector2d(h.x(), -h.y()); b = c + Eigen::Vector2d(h.x(), h.y()); break;
    }
    cv::line(out, pixel(a), pixel(b), kRed, 3, cv::LINE_AA);
  }
  for (std::size_t k = 1; k < drawing.path.size(); ++k) {
    cv::line(out, pixel(drawing.path[k - 1]), pixel(drawing.path[k]), kGreen, 1, cv::LINE_AA);
  }
  for (const Eigen::Vector2d& p : drawing.path) cv::circle(out, pixel(p), 3, kGreen, cv::FILLED, cv::LINE_AA);
  if (!drawing.path.empty()) cv::circle(out, pixel(drawing.path.front()), 6, kGreen, 2, cv::LINE_AA);
  for (const Eigen::Vector2d& p : drawing.collision_features) cv::circle(out, pixel(p), 3, kRed, cv::FILLED, cv::LINE_AA);
  cv::circle(out, pixel(drawing.target), 7, kBlack, 2, cv::LINE_AA);
  cv::drawMarker(out, pixel(drawing.target), kBlack, cv::MARKER_CROSS, 10, 2);
  return out;
}

}  // namespace planning
}  // namespace visual_collision_learning
