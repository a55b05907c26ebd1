#include "dfg_geometry/quat.hpp"

#include <cmath>

namespace dfg::geometry {

Mat3 to_matrix(Quat q) {
  double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  q.w /= n, q.x /= n, q.y /= n, q.z /= n;
  Mat3 R;
  R.m[0] = 1 - 2 * (q.y * q.y + q.z * q.z);
  R.m[1] = 2 * (q.x * q.y - q.w * q.z);
  R.m[2] = 2 * (q.x * q.z + q.w * q.y);
  R.m[3] = 2 * (q.x * q.y + q.w * q.z);
  R.m[4] = 1 - 2 * (q.x * q.x + q.z * q.z);
  R.m[5] = 2 * (q.y * q.z - q.w * q.x);
  R.m[6] = 2 * (q.x * q.z - q.w * q.y);
  R.m[7] = 2 * (q.y * q.z + q.w * q.x);
  R.m[8] = 1 - 2 * (q.x * q.x + q.y * q.y);
  return R;
}

Quat to_quat(const Mat3& R) {
  Quat q;
  double tr = R(0, 0) + R(1, 1) + R(2, 2);
  if (tr > 0) {
    double s = std::sqrt(tr + 1.0) * 2;
    q = {0.25 * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s};
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    double s = std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2)) * 2;
    q = {(R(2, 1) - R(1, 2)) / s, 0.25 * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s};
  } else if (R(1, 1) > R(2, 2)) {
    double s = std::sqrt(1.0 + R(1, 1) - R(0, 0) - R(2, 2)) * 2;
    q = {(R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, 0.25 * s, (R(1, 2) + R(2, 1)) / s};
  } else {
    double s = std::sqrt(1.0 + R(2, 2) - R(0, 0) - R(1, 1)) * 2;
    q = {(R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, 0.25 * s};
  }
  if (q.w < 0) q = {-q.w, -q.x, -q.y, -q.z};
  return q;
}

Quat slerp(Quat a, Quat b, double s) {
  double d = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (d < 0) b = {-b.w, -b.x, -b.y, -b.z}, d = -d;
  double ka, kb;
  if (d > 0.9995) {
    ka = 1 - s, kb = s;
  } else {
    double th = std::acos(d), sn = std::sin(th);
    ka = std::sin((1 - s) * th) / sn, kb = std::sin(s * th) / sn;
  }
  Quat r{ka * a.w + kb * b.w, ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z};
  double n = std::sqrt(r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z);
  return {r.w / n, r.x / n, r.y / n, r.z / n};
}

}  // namespace dfg::geometry
