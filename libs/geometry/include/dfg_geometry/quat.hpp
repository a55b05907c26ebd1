#pragma once
// Unit quaternions (Hamilton convention, w first) as the datasets store rotations.
#include "dfg_geometry/vec3.hpp"

namespace dfg::geometry {

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};
Mat3 to_matrix(Quat q);  ///< Hamilton, normalized first
Quat slerp(Quat a, Quat b, double s);
Quat to_quat(const Mat3& R);  ///< of a rotation matrix (w >= 0)

}  // namespace dfg::geometry
