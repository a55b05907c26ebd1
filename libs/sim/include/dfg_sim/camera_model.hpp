#pragma once
// Pinhole camera with radial-tangential distortion (OpenCV's model, k1 k2 p1 p2 k3):
//   x' = x r + 2 p1 x y + p2 (r2 + 2 x^2),  y' = y r + p1 (r2 + 2 y^2) + 2 p2 x y,
//   r = 1 + k1 r2 + k2 r2^2 + k3 r2^3,      u = fx x' + cx,  v = fy y' + cy
// with (x, y) = (X/Z, Y/Z) in the camera frame C (x right, y down, z forward) and pixel centres at
// integer (u, v).
#include <optional>

#include "dfg_msg/image.hpp"
#include "dfg_sim/geometry.hpp"

namespace dfg::sim {

struct Pixel {
  double u = 0, v = 0;
};

class CameraModel {
 public:
  CameraModel() = default;
  explicit CameraModel(const msg::CameraModel& m) : m_(m) {}
  const msg::CameraModel& msg() const { return m_; }
  int width() const { return m_.width; }
  int height() const { return m_.height; }

  /// Normalized undistorted (x, y) -> distorted normalized coordinates.
  void distort(double x, double y, double& xd, double& yd) const;
  /// Inverse of distort() by Newton's method; nullopt where it does not converge.
  std::optional<std::pair<double, double>> undistort(double xd, double yd) const;

  /// Projects a point in C; nullopt behind the camera (Z <= 0).
  std::optional<Pixel> project(const Vec3& Xc) const;
  /// Unit ray in C through pixel (u, v); nullopt where the distortion cannot be inverted.
  std::optional<Vec3> ray(double u, double v) const;

 private:
  msg::CameraModel m_;
};

}  // namespace dfg::sim
