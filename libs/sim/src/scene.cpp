#include "dfg_sim/scene.hpp"

#include <algorithm>
#include <cmath>

namespace dfg::sim {

namespace {

// Distance from (px, pz) to the 2D segment (ax, az)-(bx, bz).
double seg_dist2d(double px, double pz, double ax, double az, double bx, double bz) {
  double dx = bx - ax, dz = bz - az;
  double l2 = dx * dx + dz * dz;
  double t = l2 > 0 ? std::clamp(((px - ax) * dx + (pz - az) * dz) / l2, 0.0, 1.0) : 0.0;
  double ex = px - (ax + t * dx), ez = pz - (az + t * dz);
  return std::sqrt(ex * ex + ez * ez);
}

}  // namespace

const OperatorCommand* OperatorScript::active(double t) const {
  if (!present || commands.empty() || t < start || t >= end) return nullptr;
  double local = t - start;
  if (repeat_period > 0) local = std::fmod(local, repeat_period);
  const OperatorCommand* cur = nullptr;
  for (const auto& c : commands) {
    if (c.t <= local + 1e-12)
      cur = &c;
    else
      break;
  }
  if (!cur && repeat_period > 0) cur = &commands.back();  // wraps around: the last one holds
  return cur;
}

double Scene::distance(const Shape& s, const Vec3& p_S) {
  Vec3 p = s.pose.R.transposed() * (p_S - s.pose.t);
  switch (s.kind) {
    case ShapeKind::kPlane:
      return p.z;
    case ShapeKind::kRect: {
      double dx = std::max(std::abs(p.x) - s.a, 0.0), dy = std::max(std::abs(p.y) - s.b, 0.0);
      return std::sqrt(dx * dx + dy * dy + p.z * p.z);
    }
    case ShapeKind::kBox: {
      double qx = std::abs(p.x) - s.a, qy = std::abs(p.y) - s.b, qz = std::abs(p.z) - s.c;
      Vec3 q{std::max(qx, 0.0), std::max(qy, 0.0), std::max(qz, 0.0)};
      return norm(q) + std::min(std::max({qx, qy, qz}), 0.0);
    }
    case ShapeKind::kCone: {
      double rho = std::sqrt(p.x * p.x + p.y * p.y), z = p.z;
      double r0 = s.a, r1 = s.b, h = s.c;
      double d = std::min({seg_dist2d(rho, z, 0, 0, r0, 0), seg_dist2d(rho, z, r0, 0, r1, h),
                           seg_dist2d(rho, z, 0, h, r1, h)});
      bool inside = z >= 0 && z <= h && rho <= r0 + (r1 - r0) * z / h;
      return inside ? -d : d;
    }
    case ShapeKind::kCapsule: {
      double z = std::clamp(p.z, 0.0, s.c);
      return norm(Vec3{p.x, p.y, p.z - z}) - s.a;
    }
  }
  return std::numeric_limits<double>::infinity();
}

Scene::Proximity Scene::nearest(const Vec3& p, double t, bool obstacles_only) const {
  Proximity best;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    if (!o.active(t) || (obstacles_only && !o.obstacle)) continue;
    for (int si : o.shapes) {
      const Shape& s = shapes[static_cast<std::size_t>(si)];
      // bounding-sphere shortcut: the shape is no nearer than its bound
      if (std::isfinite(s.bound_radius) &&
          norm(p - s.bound_center) - s.bound_radius > best.distance)
        continue;
      double d = distance(s, p);
      if (d < best.distance) {
        best.distance = d;
        best.object = static_cast<int>(i);
      }
    }
  }
  return best;
}

int Scene::add_shape(Shape s) {
  Vec3 c_local{0, 0, 0};
  double r = std::numeric_limits<double>::infinity();
  switch (s.kind) {
    case ShapeKind::kPlane:
      break;
    case ShapeKind::kRect:
      r = std::sqrt(s.a * s.a + s.b * s.b);
      break;
    case ShapeKind::kBox:
      r = std::sqrt(s.a * s.a + s.b * s.b + s.c * s.c);
      break;
    case ShapeKind::kCone:
      c_local = {0, 0, s.c / 2};
      r = std::sqrt(std::max(s.a, s.b) * std::max(s.a, s.b) + s.c * s.c / 4);
      break;
    case ShapeKind::kCapsule:
      c_local = {0, 0, s.c / 2};
      r = s.c / 2 + s.a;
      break;
  }
  s.bound_center = s.pose.apply(c_local);
  s.bound_radius = r;
  shapes.push_back(s);
  int idx = static_cast<int>(shapes.size()) - 1;
  if (s.object >= 0) objects[static_cast<std::size_t>(s.object)].shapes.push_back(idx);
  return idx;
}

}  // namespace dfg::sim
