// Quaternions and rigid transforms: round trips and the textbook cases.
#include <gtest/gtest.h>

#include <cmath>

#include "dfg_geometry/quat.hpp"
#include "dfg_geometry/vec3.hpp"

using namespace dfg::geometry;

namespace {
void expect_mat_near(const Mat3& a, const Mat3& b, double tol) {
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(a.m[i], b.m[i], tol) << "element " << i;
}
}  // namespace

TEST(Quat, MatrixRoundTripAndTheRotationAboutZ) {
  const double a = deg2rad(30);
  const Quat qz{std::cos(a / 2), 0, 0, std::sin(a / 2)};
  expect_mat_near(to_matrix(qz), rot_z(a), 1e-15);
  const Mat3 R = rot_zyx(0.3, -0.2, 1.1);
  expect_mat_near(to_matrix(to_quat(R)), R, 1e-14);
  EXPECT_GE(to_quat(R).w, 0.0);
  // not normalized on input: to_matrix normalizes first
  expect_mat_near(to_matrix(Quat{2 * qz.w, 0, 0, 2 * qz.z}), rot_z(a), 1e-15);
}

TEST(Quat, SlerpEndsAndMiddle) {
  const Quat a{1, 0, 0, 0};
  const Quat b{std::cos(kPi / 4), 0, 0, std::sin(kPi / 4)};  // 90 deg about z
  expect_mat_near(to_matrix(slerp(a, b, 0)), to_matrix(a), 1e-15);
  expect_mat_near(to_matrix(slerp(a, b, 1)), to_matrix(b), 1e-15);
  expect_mat_near(to_matrix(slerp(a, b, 0.5)), rot_z(kPi / 4), 1e-12);
  // the short way round: -b is the same rotation
  expect_mat_near(to_matrix(slerp(a, Quat{-b.w, 0, 0, -b.z}, 0.5)), rot_z(kPi / 4), 1e-12);
}

TEST(Rigid, InverseAndComposition) {
  const Rigid T{rot_zyx(0.5, 0.1, -0.3), Vec3{1, -2, 3}};
  const Rigid I = T.inverse() * T;
  expect_mat_near(I.R, Mat3{}, 1e-15);  // M3 is the identity by default
  EXPECT_NEAR(norm(I.t), 0.0, 1e-15);
  const Vec3 x{0.2, 0.4, -1};
  const Vec3 y = T.inverse().apply(T.apply(x));
  EXPECT_NEAR(norm(y - x), 0.0, 1e-15);
}
