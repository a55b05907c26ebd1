#include "dfg_drivers/camera_model.hpp"

#include <cmath>
#include <stdexcept>

namespace dfg::drivers {

msg::CameraModel camera_model(const CameraCalibration& c, int width, int height) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string calibrated = std::to_string(c.width) + "x" + std::to_string(c.height);
  if (width <= 0 || height <= 0)
    throw std::runtime_error("camera model for an empty image " + size);
  const double aspect = static_cast<double>(width) / height;
  const double calibrated_aspect = static_cast<double>(c.width) / c.height;
  if (std::abs(aspect / calibrated_aspect - 1.0) > 0.005) {
    throw std::runtime_error("images are " + size + " but the calibration is for " + calibrated +
                             " (another aspect ratio: a crop the calibration cannot describe; "
                             "calibrate at this resolution)");
  }
  if (c.K(0, 1) != 0) {
    throw std::runtime_error("the calibration has a skew (camera_matrix[0][1] = " +
                             std::to_string(c.K(0, 1)) + "); the pipeline's camera model has none");
  }
  for (std::size_t i = 5; i < c.distortion.size(); ++i) {
    if (c.distortion[i] != 0) {
      throw std::runtime_error(
          "the calibration uses distortion terms beyond k1 k2 p1 p2 k3 (coefficient " +
          std::to_string(i + 1) + " of " + std::to_string(c.distortion.size()) +
          " is not 0); the pipeline's camera model carries only those five: calibrate with "
          "OpenCV's default model");
    }
  }
  const double sx = static_cast<double>(width) / c.width;
  const double sy = static_cast<double>(height) / c.height;
  msg::CameraModel m;
  m.width = width;
  m.height = height;
  m.fx = c.K(0, 0) * sx;
  m.fy = c.K(1, 1) * sy;
  m.cx = (c.K(0, 2) + 0.5) * sx - 0.5;
  m.cy = (c.K(1, 2) + 0.5) * sy - 0.5;
  auto d = [&c](std::size_t i) { return i < c.distortion.size() ? c.distortion[i] : 0.0; };
  m.k1 = d(0);
  m.k2 = d(1);
  m.p1 = d(2);
  m.p2 = d(3);
  m.k3 = d(4);
  return m;
}

}  // namespace dfg::drivers
