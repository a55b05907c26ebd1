#include "dfg_sim/camera_model.hpp"

#include <cmath>

namespace dfg::sim {

void CameraModel::distort(double x, double y, double& xd, double& yd) const {
  double r2 = x * x + y * y;
  double radial = 1 + r2 * (m_.k1 + r2 * (m_.k2 + r2 * m_.k3));
  xd = x * radial + 2 * m_.p1 * x * y + m_.p2 * (r2 + 2 * x * x);
  yd = y * radial + m_.p1 * (r2 + 2 * y * y) + 2 * m_.p2 * x * y;
}

std::optional<std::pair<double, double>> CameraModel::undistort(double xd, double yd) const {
  if (!m_.distorted()) return std::make_pair(xd, yd);
  double x = xd, y = yd;
  for (int it = 0; it < 50; ++it) {
    double fx, fy;
    distort(x, y, fx, fy);
    double ex = fx - xd, ey = fy - yd;
    if (std::abs(ex) < 1e-13 && std::abs(ey) < 1e-13) return std::make_pair(x, y);
    // Jacobian of distort()
    double r2 = x * x + y * y;
    double radial = 1 + r2 * (m_.k1 + r2 * (m_.k2 + r2 * m_.k3));
    double dradial = m_.k1 + r2 * (2 * m_.k2 + 3 * m_.k3 * r2);  // d radial / d r2
    double j00 = radial + x * dradial * 2 * x + 2 * m_.p1 * y + m_.p2 * 6 * x;
    double j01 = x * dradial * 2 * y + 2 * m_.p1 * x + m_.p2 * 2 * y;
    double j10 = y * dradial * 2 * x + m_.p1 * 2 * x + 2 * m_.p2 * y;
    double j11 = radial + y * dradial * 2 * y + m_.p1 * 6 * y + 2 * m_.p2 * x;
    double det = j00 * j11 - j01 * j10;
    if (std::abs(det) < 1e-12) return std::nullopt;
    x -= (j11 * ex - j01 * ey) / det;
    y -= (-j10 * ex + j00 * ey) / det;
    if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > 10 || std::abs(y) > 10)
      return std::nullopt;
  }
  double fx, fy;
  distort(x, y, fx, fy);
  if (std::abs(fx - xd) < 1e-9 && std::abs(fy - yd) < 1e-9) return std::make_pair(x, y);
  return std::nullopt;
}

std::optional<Pixel> CameraModel::project(const Vec3& X) const {
  if (X.z <= 0) return std::nullopt;
  double xd, yd;
  distort(X.x / X.z, X.y / X.z, xd, yd);
  return Pixel{m_.fx * xd + m_.cx, m_.fy * yd + m_.cy};
}

std::optional<Vec3> CameraModel::ray(double u, double v) const {
  auto n = undistort((u - m_.cx) / m_.fx, (v - m_.cy) / m_.fy);
  if (!n) return std::nullopt;
  return normalized(Vec3{n->first, n->second, 1.0});
}

}  // namespace dfg::sim
