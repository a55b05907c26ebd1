#include "pose_refinement.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace dfg::five_point {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

using Vec5 = Eigen::Matrix<double, 5, 1>;

struct Model {
  Eigen::Matrix3d R;
  Eigen::Vector3d t, u, w;  // t and a basis of its tangent plane
  Model moved(const Vec5& d) const {
    Model m;
    m.R = exp_so3(d.head<3>()) * R;
    m.t = (t + d(3) * u + d(4) * w).normalized();
    m.u = m.t.unitOrthogonal();
    m.w = m.t.cross(m.u);
    return m;
  }
  Eigen::Matrix3d E() const { return skew(t) * R; }
};

// The prior's residuals: the rotation vector of R R_prior^T and the direction change of t (its
// components in the prior's tangent plane; sin of the angle), weighted.
Vec5 prior_residual(const Model& m, const PosePrior& p) {
  const Eigen::AngleAxisd d(m.R * p.R.transpose());
  Vec5 r;
  r.head<3>() = d.angle() * d.axis() * p.rotation_weight;
  const Eigen::Vector3d u = p.t.unitOrthogonal(), w = p.t.cross(u);
  r(3) = m.t.dot(u) * p.direction_weight;
  r(4) = m.t.dot(w) * p.direction_weight;
  if (m.t.dot(p.t) < 0) r.tail<2>() *= 1e3;  // the opposite direction is never the prior's
  return r;
}

double cost(const Model& m, const std::vector<Eigen::Vector3d>& a,
            const std::vector<Eigen::Vector3d>& b, double thr2, const PosePrior* prior) {
  const Eigen::Matrix3d E = m.E();
  double c = prior ? prior_residual(m, *prior).squaredNorm() : 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double r = sampson(E, a[i], b[i]);
    c += std::min(r * r, thr2);
  }
  return c;
}

}  // namespace

double sampson(const Eigen::Matrix3d& E, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d Ea = E * a, Eb = E.transpose() * b;
  const double den = Ea.x() * Ea.x() + Ea.y() * Ea.y() + Eb.x() * Eb.x() + Eb.y() * Eb.y();
  return den > 0 ? b.dot(Ea) / std::sqrt(den) : 0.0;
}

int refine_relative_pose(Eigen::Matrix3d& R, Eigen::Vector3d& t,
                         const std::vector<Eigen::Vector3d>& a,
                         const std::vector<Eigen::Vector3d>& b, double thr, int iterations,
                         const PosePrior* prior) {
  Model m;
  m.R = R;
  m.t = t.normalized();
  m.u = m.t.unitOrthogonal();
  m.w = m.t.cross(m.u);
  const double thr2 = thr * thr;
  double c = cost(m, a, b, thr2, prior), lambda = 1e-4;
  int accepted = 0;
  constexpr double h = 1e-7;
  for (int it = 0; it < iterations; ++it) {
    // Gauss-Newton system of the correspondences inside the threshold (forward differences:
    // 5 parameters, cheap residuals)
    Eigen::Matrix<double, 5, 5> H = Eigen::Matrix<double, 5, 5>::Zero();
    Vec5 g = Vec5::Zero();
    Model mh[5];
    Eigen::Matrix3d Eh[5];
    for (int k = 0; k < 5; ++k) {
      Vec5 d = Vec5::Zero();
      d(k) = h;
      mh[k] = m.moved(d);
      Eh[k] = mh[k].E();
    }
    const Eigen::Matrix3d E = m.E();
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double r = sampson(E, a[i], b[i]);
      if (r * r > thr2) continue;
      Vec5 J;
      for (int k = 0; k < 5; ++k) J(k) = (sampson(Eh[k], a[i], b[i]) - r) / h;
      H.noalias() += J * J.transpose();
      g.noalias() += J * r;
    }
    if (prior) {
      const Vec5 r = prior_residual(m, *prior);
      Eigen::Matrix<double, 5, 5> J;
      for (int k = 0; k < 5; ++k) J.col(k) = (prior_residual(mh[k], *prior) - r) / h;
      H.noalias() += J.transpose() * J;
      g.noalias() += J.transpose() * r;
    }
    bool improved = false;
    for (int tries = 0; tries < 5 && !improved; ++tries) {
      Eigen::Matrix<double, 5, 5> A = H;
      A.diagonal() *= 1.0 + lambda;
      const Vec5 step = -A.ldlt().solve(g);
      if (!step.allFinite()) break;
      const Model next = m.moved(step);
      const double cn = cost(next, a, b, thr2, prior);
      if (cn < c) {
        m = next;
        c = cn;
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = true;
        ++accepted;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  R = m.R;
  t = m.t;
  return accepted;
}

bool depths(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Eigen::Vector3d& a,
            const Eigen::Vector3d& b, double& z1, double& z2) {
  // z2 b = z1 R a + t  ->  [R a, -b] [z1 z2]^T = -t, least squares
  const Eigen::Vector3d ra = R * a;
  const double A11 = ra.dot(ra), A12 = -ra.dot(b), A22 = b.dot(b);
  const double r1 = -ra.dot(t), r2 = b.dot(t);
  const double det = A11 * A22 - A12 * A12;
  if (!(std::abs(det) > 1e-12 * A11 * A22)) return false;
  z1 = (A22 * r1 - A12 * r2) / det;
  z2 = (A11 * r2 - A12 * r1) / det;
  return true;
}

}  // namespace dfg::five_point
