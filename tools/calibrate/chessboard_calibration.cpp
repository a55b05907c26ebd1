#include "chessboard_calibration.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace dfg::calibrate {

bool find_corners(const cv::Mat& image, const BoardSpec& board, std::vector<cv::Point2f>& corners) {
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else
    gray = image;
  corners.clear();
  const int flags =
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  if (!cv::findChessboardCorners(gray, board.inner_corners, corners, flags)) return false;
  // The refinement window must stay inside one square: a quarter of the smallest corner spacing
  // (at most 11 px, OpenCV's sample value), so that small boards far away are refined right.
  double spacing = 1e9;
  for (int r = 0; r < board.inner_corners.height; ++r)
    for (int c = 0; c + 1 < board.inner_corners.width; ++c) {
      const int i = r * board.inner_corners.width + c;
      spacing = std::min(spacing, double(cv::norm(corners[i] - corners[i + 1])));
    }
  const int win = std::clamp(static_cast<int>(spacing / 4), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
  return true;
}

std::vector<View> spread(const std::vector<View>& views, int max_views) {
  if (max_views <= 0 || static_cast<int>(views.size()) <= max_views) return views;
  std::vector<View> out;
  for (int k = 0; k < max_views; ++k) {
    const std::size_t i =
        static_cast<std::size_t>(std::llround(double(k) * (views.size() - 1) / (max_views - 1)));
    out.push_back(views[i]);
  }
  return out;
}

CalibrationResult calibrate(const std::vector<View>& views, const cv::Size& image_size,
                            const BoardSpec& board, bool fix_k3) {
  if (views.size() < 3) throw std::invalid_argument("calibration needs at least 3 views");
  std::vector<cv::Point3f> model;
  for (int r = 0; r < board.inner_corners.height; ++r)
    for (int c = 0; c < board.inner_corners.width; ++c)
      model.emplace_back(static_cast<float>(c * board.square_size),
                         static_cast<float>(r * board.square_size), 0.f);
  std::vector<std::vector<cv::Point3f>> object(views.size(), model);
  std::vector<std::vector<cv::Point2f>> image;
  for (const auto& v : views) image.push_back(v.corners);
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = fix_k3 ? cv::CALIB_FIX_K3 : 0;
  const double rms = cv::calibrateCamera(object, image, image_size, K, D, rvecs, tvecs, flags);
  CalibrationResult r;
  r.calibration.width = image_size.width;
  r.calibration.height = image_size.height;
  r.calibration.K = cv::Matx33d(K);
  r.calibration.distortion.assign(D.begin<double>(), D.end<double>());
  r.calibration.reprojection_error = rms;
  r.views_used = static_cast<int>(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    std::vector<cv::Point2f> proj;
    cv::projectPoints(model, rvecs[i], tvecs[i], K, D, proj);
    double s = 0;
    for (std::size_t k = 0; k < proj.size(); ++k) {
      const cv::Point2f d = proj[k] - views[i].corners[k];
      s += d.dot(d);
    }
    const double e = std::sqrt(s / proj.size());
    if (e > r.worst_view_error) {
      r.worst_view_error = e;
      r.worst_view_frame = views[i].frame;
    }
  }
  return r;
}

}  // namespace dfg::calibrate
