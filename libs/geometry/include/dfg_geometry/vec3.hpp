#pragma once
// Small fixed-size vector and matrix types for the simulator's hot loops (ray casting, distance
// queries). Plain structs, no allocation; doubles by default, floats in the renderer.
#include <cmath>

namespace dfg::geometry {

template <class T>
struct V3 {
  T x = 0, y = 0, z = 0;
  constexpr V3() = default;
  constexpr V3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
  template <class U>
  constexpr explicit V3(const V3<U>& o)
      : x(static_cast<T>(o.x)), y(static_cast<T>(o.y)), z(static_cast<T>(o.z)) {}
  constexpr V3 operator+(const V3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr V3 operator-(const V3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr V3 operator-() const { return {-x, -y, -z}; }
  constexpr V3 operator*(T s) const { return {x * s, y * s, z * s}; }
  constexpr V3 operator/(T s) const { return {x / s, y / s, z / s}; }
  V3& operator+=(const V3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  V3& operator-=(const V3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  V3& operator*=(T s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  constexpr T operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};

template <class T>
constexpr T dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
constexpr V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
T norm(const V3<T>& a) {
  return std::sqrt(dot(a, a));
}
template <class T>
V3<T> normalized(const V3<T>& a) {
  T n = norm(a);
  return n > 0 ? a / n : a;
}

/// Row-major 3x3 matrix.
template <class T>
struct M3 {
  T m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  constexpr T operator()(int r, int c) const { return m[r * 3 + c]; }
  T& operator()(int r, int c) { return m[r * 3 + c]; }
  constexpr V3<T> operator*(const V3<T>& v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
            m[6] * v.x + m[7] * v.y + m[8] * v.z};
  }
  M3 operator*(const M3& o) const {
    M3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r.m[i * 3 + j] = m[i * 3] * o.m[j] + m[i * 3 + 1] * o.m[3 + j] + m[i * 3 + 2] * o.m[6 + j];
    return r;
  }
  M3 transposed() const {
    M3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i * 3 + j] = m[j * 3 + i];
    return r;
  }
  /// Column c as a vector.
  V3<T> col(int c) const { return {m[c], m[3 + c], m[6 + c]}; }
  static M3 from_cols(const V3<T>& a, const V3<T>& b, const V3<T>& c) {
    M3 r;
    r.m[0] = a.x, r.m[1] = b.x, r.m[2] = c.x;
    r.m[3] = a.y, r.m[4] = b.y, r.m[5] = c.y;
    r.m[6] = a.z, r.m[7] = b.z, r.m[8] = c.z;
    return r;
  }
  template <class U>
  M3<U> cast() const {
    M3<U> r;
    for (int i = 0; i < 9; ++i) r.m[i] = static_cast<U>(m[i]);
    return r;
  }
};

using Vec3 = V3<double>;
using Vec3f = V3<float>;
using Mat3 = M3<double>;
using Mat3f = M3<float>;

/// Elementary rotations (right-handed, active): Rx(a) turns y towards z.
inline Mat3 rot_x(double a) {
  double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r.m[4] = c, r.m[5] = -s, r.m[7] = s, r.m[8] = c;
  return r;
}
inline Mat3 rot_y(double a) {
  double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r.m[0] = c, r.m[2] = s, r.m[6] = -s, r.m[8] = c;
  return r;
}
inline Mat3 rot_z(double a) {
  double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r.m[0] = c, r.m[1] = -s, r.m[3] = s, r.m[4] = c;
  return r;
}

/// Rotation from roll/pitch/yaw as the scene file gives them: R = Rz(yaw) * Ry(pitch) * Rx(roll).
inline Mat3 rot_zyx(double yaw, double pitch, double roll) {
  return rot_z(yaw) * rot_y(pitch) * rot_x(roll);
}

/// A rigid transform X_parent = R * X_child + t.
struct Rigid {
  Mat3 R;
  Vec3 t;
  Vec3 apply(const Vec3& x) const { return R * x + t; }
  Rigid inverse() const {
    Mat3 Rt = R.transposed();
    return {Rt, -(Rt * t)};
  }
  Rigid operator*(const Rigid& o) const { return {R * o.R, R * o.t + t}; }
};

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double d) { return d * kPi / 180.0; }

/// Wraps an angle to [-pi, pi].
inline double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

}  // namespace dfg::geometry
