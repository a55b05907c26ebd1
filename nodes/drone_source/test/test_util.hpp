#pragma once
// Helpers shared by drone_source's tests: the data folder, temporary scene files, and an
// independent implementation of the thesis' IMU integration (eqs. 3.1-3.4) to check navdata by.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "dfg_msg/imu.hpp"
#include "dfg_msg/pose.hpp"
#include "temp_files.hpp"

namespace dfg::drone_source::test {

using test_support::data_dir;
using test_support::repo_dir;
using test_support::temp_dir;
using test_support::write_temp;

/// 3x3 row-major helpers, written here from the textbook definitions (not the node's code).
struct R3 {
  double m[9];
  static R3 id() { return {{1, 0, 0, 0, 1, 0, 0, 0, 1}}; }
  static R3 rx(double a) {
    return {{1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}};
  }
  static R3 ry(double a) {
    return {{std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)}};
  }
  static R3 rz(double a) {
    return {{std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}};
  }
  R3 operator*(const R3& o) const {
    R3 r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        r.m[i * 3 + j] = 0;
        for (int k = 0; k < 3; ++k) r.m[i * 3 + j] += m[i * 3 + k] * o.m[k * 3 + j];
      }
    return r;
  }
  void apply(const double v[3], double out[3]) const {
    for (int i = 0; i < 3; ++i)
      out[i] = m[i * 3] * v[0] + m[i * 3 + 1] * v[1] + m[i * 3 + 2] * v[2];
  }
};

/// Rotation angle (rad) between two row-major rotations.
inline double angle_between(const std::array<double, 9>& a, const double* b) {
  double tr = 0;  // trace(a^T b)
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) tr += a[static_cast<std::size_t>(k * 3 + i)] * b[k * 3 + i];
  double c = std::max(-1.0, std::min(1.0, (tr - 1) / 2));
  return std::acos(c);
}

/// The thesis' IMU localization (3.2): angles offset by the first message's, axes swapped by
/// eq. 3.1, R_WC = Ry(rot_y^C) Rx(rot_x^C) Rz(rot_z^C) (order y -> x -> z), v^C by eq. 3.2,
/// v^W = R_WC v^C (3.3), x^W = sum v_i^W dt_i (3.4).
struct ThesisIntegrator {
  bool init = false;
  double r0x = 0, r0y = 0, r0z = 0;
  std::int64_t last = 0;
  double x[3] = {0, 0, 0};
  R3 R = R3::id();
  void add(const msg::Imu& m) {
    if (!init) {
      init = true;
      r0x = m.rot_x, r0y = m.rot_y, r0z = m.rot_z;
      last = m.stamp;
    }
    double rcx = -(m.rot_y - r0y), rcy = -(m.rot_z - r0z), rcz = m.rot_x - r0x;  // eq. 3.1
    R = R3::ry(rcy) * R3::rx(rcx) * R3::rz(rcz);
    double vc[3] = {-m.v_y, -m.v_z, m.v_x};  // eq. 3.2
    double vw[3];
    R.apply(vc, vw);  // eq. 3.3
    double dt = static_cast<double>(m.stamp - last) * 1e-9;
    for (int i = 0; i < 3; ++i) x[i] += vw[i] * dt;  // eq. 3.4
    last = m.stamp;
  }
};

}  // namespace dfg::drone_source::test
