#pragma once
// Geometry value types shared by the message set. Row-major, SI units, no Eigen dependency
// (nodes map these onto Eigen/OpenCV types without copying where they need to).
#include <array>

namespace dfg::msg {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3& a, const Vec3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
};

struct Point3f {
  float x = 0, y = 0, z = 0;
  friend bool operator==(const Point3f& a, const Point3f& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
};

/// A rigid transform X_parent = R * X_child + t. For a camera Pose: child = camera frame C
/// (x right, y down, z forward), parent = world frame W (the camera frame at start-up), so t is
/// the camera centre in W.
struct Transform {
  std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major rotation
  Vec3 t;
  friend bool operator==(const Transform& a, const Transform& b) {
    return a.R == b.R && a.t == b.t;
  }
};

}  // namespace dfg::msg
