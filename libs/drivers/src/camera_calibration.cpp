#include "dfg_drivers/camera_calibration.hpp"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include <opencv2/core/persistence.hpp>

namespace dfg::drivers {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& why) {
  throw std::runtime_error(what + ": " + why);
}

cv::FileNode required(const cv::FileStorage& fs, const char* key, const std::string& what) {
  cv::FileNode n = fs[key];
  if (n.empty() || n.isNone()) fail(what, std::string("missing key '") + key + "'");
  return n;
}

int read_size(const cv::FileStorage& fs, const char* key, const std::string& what) {
  const cv::FileNode n = required(fs, key, what);
  if (!n.isInt()) fail(what, std::string("'") + key + "' must be an integer (pixels)");
  return static_cast<int>(n);
}

cv::Mat read_matrix(const cv::FileStorage& fs, const char* key, const std::string& what) {
  const cv::FileNode n = required(fs, key, what);
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception& e) {
    fail(what, std::string("'") + key + "' is not an OpenCV matrix (" + e.what() + ")");
  }
  if (m.empty()) fail(what, std::string("'") + key + "' is not an OpenCV matrix (!!opencv-matrix)");
  if (m.channels() != 1) fail(what, std::string("'") + key + "' must have one channel");
  m.convertTo(m, CV_64F);
  return m;
}

}  // namespace

void validate_camera_calibration(const CameraCalibration& c, const std::string& what) {
  if (c.width <= 0 || c.height <= 0) {
    fail(what, "image size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                   " must be positive");
  }
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(c.K.val[i])) fail(what, "camera_matrix has a NaN or infinite entry");
  }
  const double fx = c.K(0, 0), fy = c.K(1, 1), cx = c.K(0, 2), cy = c.K(1, 2);
  if (fx <= 0 || fy <= 0) fail(what, "camera_matrix focal lengths fx, fy must be positive");
  if (c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 || c.K(2, 2) != 1) {
    fail(what, "camera_matrix must be [fx s cx; 0 fy cy; 0 0 1]");
  }
  if (cx < 0 || cx > c.width || cy < 0 || cy > c.height) {
    fail(what, "principal point (" + std::to_string(cx) + ", " + std::to_string(cy) +
                   ") lies outside the " + std::to_string(c.width) + "x" +
                   std::to_string(c.height) + " image");
  }
  const std::size_t n = c.distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    fail(what, "distortion_coefficients has " + std::to_string(n) +
                   " entries; OpenCV's model takes 4, 5, 8, 12 or 14");
  }
  for (double d : c.distortion) {
    if (!std::isfinite(d)) fail(what, "distortion_coefficients has a NaN or infinite entry");
  }
}

CameraCalibration read_camera_calibration(const std::string& path) {
  const std::string what = "camera calibration " + path;
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) fail(what, "cannot open the file");
  } catch (const cv::Exception& e) {
    fail(what, std::string("not an OpenCV YAML/XML/JSON file (") + e.what() + ")");
  }
  CameraCalibration c;
  c.width = read_size(fs, "image_width", what);
  c.height = read_size(fs, "image_height", what);
  const cv::Mat k = read_matrix(fs, "camera_matrix", what);
  if (k.rows != 3 || k.cols != 3) {
    fail(what, "camera_matrix is " + std::to_string(k.rows) + "x" + std::to_string(k.cols) +
                   ", must be 3x3");
  }
  c.K = cv::Matx33d(k.ptr<double>());
  const cv::Mat d = read_matrix(fs, "distortion_coefficients", what);
  if (d.rows != 1 && d.cols != 1) fail(what, "distortion_coefficients must be a vector");
  c.distortion.assign(d.ptr<double>(), d.ptr<double>() + d.total());
  const cv::FileNode err = fs["avg_reprojection_error"];
  if (!err.empty() && !err.isNone()) {
    if (!err.isReal() && !err.isInt()) fail(what, "avg_reprojection_error must be a number");
    c.reprojection_error = static_cast<double>(err);
  }
  validate_camera_calibration(c, what);
  return c;
}

CameraCalibration read_camera_calibration(const std::string& path, const NodeEnv& env) {
  namespace fs = std::filesystem;
  const std::string resolved = env.resolve_path(path);
  std::error_code ec;
  if (path.empty() || fs::exists(resolved, ec)) return read_camera_calibration(resolved);
  std::string tried;
  if (!fs::path(path).is_absolute() && !env.graph_dir().empty())
    tried += "\n  " + (fs::path(env.graph_dir()) / path).lexically_normal().string();
  tried += "\n  " + fs::path(path).lexically_normal().string();
  throw std::runtime_error("camera calibration '" + path + "' not found; looked at:" + tried);
}

void write_camera_calibration(const std::string& path, const CameraCalibration& c) {
  const std::string what = "camera calibration " + path;
  validate_camera_calibration(c, what);
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE)) fail(what, "cannot write the file");
    const std::time_t now = std::time(nullptr);
    char stamp[64] = {};
    std::tm utc{};
    gmtime_r(&now, &utc);
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &utc);
    fs << "calibration_time" << stamp;
    fs << "image_width" << c.width;
    fs << "image_height" << c.height;
    fs << "camera_matrix" << cv::Mat(c.K);
    // No distortion is written as k1 k2 p1 p2 k3 = 0 (FileStorage has no empty matrix to read).
    const std::vector<double> d = c.distortion.empty() ? std::vector<double>(5, 0.0) : c.distortion;
    fs << "distortion_coefficients" << cv::Mat(d, true).reshape(1, 1);
    if (c.reprojection_error >= 0) fs << "avg_reprojection_error" << c.reprojection_error;
    fs.release();
  } catch (const cv::Exception& e) {
    fail(what, std::string("cannot write the file (") + e.what() + ")");
  }
}

}  // namespace dfg::drivers
