#include "check_rectangle.hpp"

#include <algorithm>
#include <cmath>

namespace dfg::query_server {
namespace {

Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec scale(const Vec& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec normalized(const Vec& a) { return scale(a, 1.0 / std::sqrt(dot(a, a))); }

}  // namespace

CheckRectangle check_rectangle(const msg::Transform& T, double alpha, double beta, double width,
                               double height, double spacing, RectangleFrame frame) {
  // camera axes in W: the columns of R
  Vec right{T.R[0], T.R[3], T.R[6]}, down{T.R[1], T.R[4], T.R[7]}, forward{T.R[2], T.R[5], T.R[8]};
  if (frame == RectangleFrame::kLevel) {
    const Vec w_down{0, 1, 0};
    const Vec level = add(forward, scale(w_down, -dot(forward, w_down)));
    if (dot(level, level) >
        1e-12) {  // looking straight up or down has no heading: keep the camera's
      forward = normalized(level);
      down = w_down;
      right = cross(down, forward);
    }
  }
  const Vec up = scale(down, -1.0);
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const Vec heading = add(scale(forward, ca), scale(right, -sa));

  CheckRectangle r;
  r.centre = {T.t.x, T.t.y, T.t.z};
  r.direction = add(scale(heading, cb), scale(up, sb));
  r.width_axis = add(scale(right, ca), scale(forward, sa));
  r.height_axis = add(scale(up, cb), scale(heading, -sb));
  const long cols = std::max(1L, std::lround(width / spacing));
  const long rows = std::max(1L, std::lround(height / spacing));
  r.starts.reserve(static_cast<std::size_t>(cols * rows));
  for (long j = 0; j < rows; ++j)
    for (long i = 0; i < cols; ++i) {
      const double s = ((static_cast<double>(i) + 0.5) / static_cast<double>(cols) - 0.5) * width;
      const double t = ((static_cast<double>(j) + 0.5) / static_cast<double>(rows) - 0.5) * height;
      r.starts.push_back(add(r.centre, add(scale(r.width_axis, s), scale(r.height_axis, t))));
    }
  return r;
}

}  // namespace dfg::query_server
