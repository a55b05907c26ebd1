#pragma once
// Camera calibration from views of a chessboard (Zhang's method as OpenCV implements it):
// inner corners found per view (findChessboardCorners + cornerSubPix), then calibrateCamera.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "dfg_drivers/camera_calibration.hpp"

namespace dfg::calibrate {

struct BoardSpec {
  cv::Size inner_corners{9, 6};  ///< corners per row and per column (squares minus one)
  double square_size = 0.025;    ///< m (any unit: it only scales the extrinsics)
};

/// One frame's corners, or none when the board is not (fully) visible.
struct View {
  int frame = -1;  ///< index in the input
  std::vector<cv::Point2f> corners;
};

/// Finds the board's inner corners with sub-pixel refinement; false when not found whole.
bool find_corners(const cv::Mat& image, const BoardSpec& board, std::vector<cv::Point2f>& corners);

struct CalibrationResult {
  drivers::CameraCalibration calibration;  ///< reprojection_error = RMS over all corners (px)
  int views_used = 0;
  double worst_view_error = 0;  ///< RMS of the worst view (px)
  int worst_view_frame = -1;
};

/// Calibrates from the views (at least 3; throws std::invalid_argument otherwise). `fix_k3` keeps
/// k3 at 0 (narrow lenses, few views: k3 otherwise over-fits).
CalibrationResult calibrate(const std::vector<View>& views, const cv::Size& image_size,
                            const BoardSpec& board, bool fix_k3);

/// Chooses at most `max_views` of the views, evenly spread over the input (a video holds many
/// near-identical frames; they add time, not information).
std::vector<View> spread(const std::vector<View>& views, int max_views);

}  // namespace dfg::calibrate
