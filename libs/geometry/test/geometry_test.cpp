// Quaternions and rigid transforms: round trips and the textbook cases.
#include <gtest/gtest.h>

#include <cmath>

#include "dfg_geometry/pose_msg.hpp"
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

TEST(PoseMsg, ReadsARotationAndRejectsWhatIsNone) {
  dfg::msg::Pose p;
  p.T.R = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // 90 deg about z
  p.T.t = {1, 2, 3};
  Eigen::Matrix3d R;
  Eigen::Vector3d c;
  ASSERT_TRUE(dfg::geometry::pose_from_msg(p, R, c));
  EXPECT_EQ(R(0, 1), -1.0);
  EXPECT_EQ(c, Eigen::Vector3d(1, 2, 3));
  dfg::msg::Pose bad = p;
  bad.T.t.y = NAN;
  EXPECT_FALSE(dfg::geometry::pose_from_msg(bad, R, c));
  bad = p;
  bad.T.R[8] = INFINITY;
  EXPECT_FALSE(dfg::geometry::pose_from_msg(bad, R, c));
  bad = p;
  bad.T.R[8] = -1;  // a reflection
  EXPECT_FALSE(dfg::geometry::pose_from_msg(bad, R, c));
  bad = p;
  bad.T.R[0] = 0.01;  // columns no longer orthonormal
  EXPECT_FALSE(dfg::geometry::pose_from_msg(bad, R, c));
  bad.T.R[0] = 0.0005;  // within the tolerance
  EXPECT_TRUE(dfg::geometry::pose_from_msg(bad, R, c));
}

TEST(PoseMsg, AnUndistortedCameraForItsImage) {
  dfg::msg::Image img;
  img.width = 640, img.height = 360;
  img.camera.width = 640, img.camera.height = 360;
  img.camera.fx = img.camera.fy = 565, img.camera.cx = 319.5, img.camera.cy = 179.5;
  EXPECT_TRUE(dfg::geometry::undistorted_camera_usable(img));
  auto bad = img;
  bad.camera.k1 = -0.2;
  EXPECT_FALSE(dfg::geometry::undistorted_camera_usable(bad));
  bad = img;
  bad.camera.fx = 0;
  EXPECT_FALSE(dfg::geometry::undistorted_camera_usable(bad));
  bad = img;
  bad.camera.cy = NAN;
  EXPECT_FALSE(dfg::geometry::undistorted_camera_usable(bad));
  bad = img;
  bad.camera.width = 320;  // a model for another size
  EXPECT_FALSE(dfg::geometry::undistorted_camera_usable(bad));
  bad = img;
  bad.camera.width = bad.camera.height = 0;  // no size given: any
  EXPECT_TRUE(dfg::geometry::undistorted_camera_usable(bad));
}
