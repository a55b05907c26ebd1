#pragma once
// A pinhole camera's intrinsics and distortion, in the YAML file OpenCV's calibration sample
// (samples/cpp/calibration.cpp) and `dfg-calibrate` write: cv::FileStorage with the keys
// image_width, image_height, camera_matrix (3x3), distortion_coefficients (OpenCV's model:
// k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]]) and avg_reprojection_error (px).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "dfg/node_env.hpp"

namespace dfg::drivers {

struct CameraCalibration {
  int width = 0;   // px, of the images the calibration was made for
  int height = 0;  // px
  cv::Matx33d K = cv::Matx33d::eye();
  std::vector<double> distortion;  // 0, 4, 5, 8, 12 or 14 coefficients (OpenCV's order)
  double reprojection_error = -1;  // px RMS; -1 where the file does not say
};

// Throws std::runtime_error naming the file and the key on a missing or unreadable file, a
// missing key, or a value that is no calibration (size <= 0, K not 3x3 or with fx/fy <= 0 or a
// principal point outside the image, a distortion count OpenCV does not know, a NaN).
// avg_reprojection_error is optional (hand-written files often lack it).
CameraCalibration read_camera_calibration(const std::string& path);

// A node's `calibration` parameter: a relative path is the graph file's folder's, else the
// working directory's (NodeEnv::resolve_path); a file in neither throws std::runtime_error
// naming every place looked at. Then read_camera_calibration.
CameraCalibration read_camera_calibration(const std::string& path, const NodeEnv& env);

// Writes the keys above (and a calibration_time; no distortion as five zeros); throws
// std::runtime_error if it cannot.
void write_camera_calibration(const std::string& path, const CameraCalibration& calibration);

// The checks read_camera_calibration applies; throws std::runtime_error with `what` prefixed.
void validate_camera_calibration(const CameraCalibration& calibration, const std::string& what);

}  // namespace dfg::drivers
