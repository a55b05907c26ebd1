#include "epipolar_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

namespace dfg::depth_filter {

float GrayView::bilinear(double x, double y) const {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const float* r0 = data + static_cast<std::ptrdiff_t>(y0) * stride + x0;
  const float* r1 = r0 + stride;
  return (1 - ay) * ((1 - ax) * r0[0] + ax * r0[1]) + ay * ((1 - ax) * r1[0] + ax * r1[1]);
}

bool extract_patch(const GrayView& img, int u, int v, float min_std, Patch& out) {
  if (u < kPatchHalf || v < kPatchHalf || u >= img.width - kPatchHalf ||
      v >= img.height - kPatchHalf)
    return false;
  double sum = 0;
  int i = 0;
  for (int dy = -kPatchHalf; dy <= kPatchHalf; ++dy)
    for (int dx = -kPatchHalf; dx <= kPatchHalf; ++dx, ++i) {
      out[static_cast<std::size_t>(i)] = img.at(u + dx, v + dy);
      sum += out[static_cast<std::size_t>(i)];
    }
  const float mean = static_cast<float>(sum / kPatchArea);
  double sq = 0;
  for (float& x : out) {
    x -= mean;
    sq += double{x} * x;
  }
  if (std::sqrt(sq / kPatchArea) < min_std) return false;
  const float inv = static_cast<float>(1.0 / std::sqrt(sq));
  for (float& x : out) x *= inv;
  return true;
}

double triangulate_range(const RelativePose& T, const Eigen::Vector3d& f_ref,
                         const Eigen::Vector3d& f_cur) {
  // d_ref * R f_ref + t = d_cur * f_cur, in least squares over (d_ref, d_cur).
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = T.R * f_ref;
  A.col(1) = -f_cur;
  const Eigen::Matrix2d AtA = A.transpose() * A;
  const double det = AtA.determinant();
  if (!(std::abs(det) > 1e-12)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d d = AtA.inverse() * (A.transpose() * -T.t);
  return d.x();
}

double inverse_range_variance(const Eigen::Vector3d& f_ref, double d, const Eigen::Vector3d& c_cur,
                              double pixel_angle) {
  // Triangle reference centre - point - current centre: alpha at the reference centre, beta at
  // the current one. One pixel more of beta moves the point along f_ref to d_plus (law of
  // sines); the spread d_plus - d, taken both ways in inverse range, is the standard deviation.
  const double t_norm = c_cur.norm();
  const Eigen::Vector3d a = f_ref * d - c_cur;
  const double a_norm = a.norm();
  if (!(t_norm > 0) || !(a_norm > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double alpha = std::acos(std::clamp(f_ref.dot(c_cur) / t_norm, -1.0, 1.0));
  const double beta = std::acos(std::clamp(-a.dot(c_cur) / (t_norm * a_norm), -1.0, 1.0));
  const double beta_plus = beta + pixel_angle;
  const double gamma = M_PI - alpha - beta_plus;
  double tau;
  if (gamma <= 1e-9)
    tau = d;  // one pixel more puts the point at infinity: an uncertainty as large as the range
  else
    tau = std::max(t_norm * std::sin(beta_plus) / std::sin(gamma) - d, 0.0);
  const double tau_inv = 0.5 * (1.0 / std::max(1e-7, d - tau) - 1.0 / (d + tau));
  return tau_inv * tau_inv;
}

namespace {

// ZNCC in one pass: the reference patch has zero mean and unit norm, so
//   zncc = sum(c_i r_i) / sqrt(sum c_i^2 - n mean(c)^2)
// needs neither the candidate's mean first nor a second loop. Per-column partial sums (one
// lane per patch column) keep the inner loop free of a serial dependency.
float zncc_from_sums(const std::array<float, kPatchSide>& s1,
                     const std::array<float, kPatchSide>& s2,
                     const std::array<float, kPatchSide>& d) {
  float sum = 0, sq = 0, dot = 0;
  for (int i = 0; i < kPatchSide; ++i) {
    sum += s1[static_cast<std::size_t>(i)];
    sq += s2[static_cast<std::size_t>(i)];
    dot += d[static_cast<std::size_t>(i)];
  }
  const float var = sq - sum * sum / kPatchArea;
  if (var < 1e-3f) return 0;  // a flat candidate correlates with nothing
  return dot / std::sqrt(var);
}

/// ZNCC of the reference patch with the current image sampled at p + A * offset.
float zncc_at(const GrayView& cur, const Patch& ref, const Eigen::Vector2d& p,
              const std::array<Eigen::Vector2d, kPatchArea>& offsets) {
  std::array<float, kPatchSide> s1{}, s2{}, d{};
  for (int i = 0; i < kPatchArea; ++i) {
    const Eigen::Vector2d q = p + offsets[static_cast<std::size_t>(i)];
    const float c = cur.bilinear(q.x(), q.y());
    const auto lane = static_cast<std::size_t>(i % kPatchSide);
    s1[lane] += c;
    s2[lane] += c * c;
    d[lane] += c * ref[static_cast<std::size_t>(i)];
  }
  return zncc_from_sums(s1, s2, d);
}

/// The reference patch in rows of 8 floats, the 8th zero: the translated score then runs on
/// whole 8-wide rows, which the compiler vectorizes.
constexpr int kLanes = 8;
static_assert(kPatchSide < kLanes, "one padding column per row");
using PaddedPatch = std::array<float, kPatchSide * kLanes>;

void pad(const Patch& ref, PaddedPatch& out) {
  for (int dy = 0; dy < kPatchSide; ++dy)
    for (int dx = 0; dx < kLanes; ++dx)
      out[static_cast<std::size_t>(dy * kLanes + dx)] =
          dx < kPatchSide ? ref[static_cast<std::size_t>(dy * kPatchSide + dx)] : 0.0f;
}

/// The same where the warp is a pure translation (all offsets integer): one set of bilinear
/// weights for the whole patch, rows read straight from memory (8 values each; the 8th,
/// outside the patch, is masked out of the sums and meets a zero in the reference).
float zncc_translated(const GrayView& cur, const PaddedPatch& ref, const Eigen::Vector2d& p) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y());
  const int x0 = static_cast<int>(fx) - kPatchHalf, y0 = static_cast<int>(fy) - kPatchHalf;
  const float ax = static_cast<float>(p.x() - fx), ay = static_cast<float>(p.y() - fy);
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
  static constexpr float kMask[kLanes] = {1, 1, 1, 1, 1, 1, 1, 0};
  float s1[kLanes] = {}, s2[kLanes] = {}, d[kLanes] = {};
  for (int dy = 0; dy < kPatchSide; ++dy) {
    const float* r0 = cur.data + static_cast<std::ptrdiff_t>(y0 + dy) * cur.stride + x0;
    const float* r1 = r0 + cur.stride;
    const float* rr = ref.data() + dy * kLanes;
    for (int dx = 0; dx < kLanes; ++dx) {
      const float c = w00 * r0[dx] + w01 * r0[dx + 1] + w10 * r1[dx] + w11 * r1[dx + 1];
      const float cm = c * kMask[dx];
      s1[dx] += cm;
      s2[dx] += cm * c;
      d[dx] += c * rr[dx];
    }
  }
  float sum = 0, sq = 0, dot = 0;
  for (int i = 0; i < kLanes; ++i) sum += s1[i], sq += s2[i], dot += d[i];
  const float var = sq - sum * sum / kPatchArea;
  if (var < 1e-3f) return 0;
  return dot / std::sqrt(var);
}

}  // namespace

SearchResult search_epipolar(const Pinhole& cam, const GrayView& cur, const RelativePose& T,
                             const SearchRequest& req, const SearchParams& p) {
  using Status = SearchResult::Status;
  SearchResult out;
  // Ranges of the interval, then cut to the part in front of the current camera:
  // z_cur(d) = (R f)_z d + t_z must exceed near_z.
  double d_lo = 1.0 / req.rho_hi, d_hi = 1.0 / req.rho_lo;
  const Eigen::Vector3d Rf = T.R * req.f_ref;
  if (Rf.z() > 1e-12) {
    d_lo = std::max(d_lo, (p.near_z - T.t.z()) / Rf.z());
  } else if (Rf.z() < -1e-12) {
    d_hi = std::min(d_hi, (p.near_z - T.t.z()) / Rf.z());
  } else if (T.t.z() <= p.near_z) {
    out.status = Status::kBehind;
    return out;
  }
  if (!(d_lo < d_hi)) {
    out.status = Status::kBehind;
    return out;
  }
  const auto proj = [&](double d) { return cam.project(Rf * d + T.t); };
  const Eigen::Vector2d p_near = proj(d_lo), p_far = proj(d_hi);
  // The line's direction, from a span around the mean that is never degenerate while there is
  // a baseline (a converged seed's interval may be shorter than a pixel).
  const double d_mu = std::clamp(1.0 / req.rho_mu, d_lo, d_hi);
  Eigen::Vector2d dir = proj(std::max(d_lo, d_mu / 1.5)) - proj(std::min(d_hi, d_mu * 1.5));
  if (!(dir.norm() > 1e-9)) dir = p_near - p_far;
  if (!(dir.norm() > 1e-9) || !dir.allFinite()) {
    out.status = Status::kNoMatch;
    return out;
  }
  dir.normalize();
  if (std::abs(dir.dot(req.grad_dir)) < p.min_edge_cos) {
    out.status = Status::kEdgeParallel;
    return out;
  }
  // Affine warp reference -> current of a fronto-parallel plane through the seed at d_mu.
  const double z_ref = d_mu * req.f_ref.z();
  const auto at_depth = [&](double u, double v) {
    return Eigen::Vector3d((u - cam.cx) / cam.fx * z_ref, (v - cam.cy) / cam.fy * z_ref, z_ref);
  };
  const Eigen::Vector2d c0 = cam.project(T.R * at_depth(req.px_ref.x(), req.px_ref.y()) + T.t);
  Eigen::Matrix2d A;
  A.col(0) = cam.project(T.R * at_depth(req.px_ref.x() + 1, req.px_ref.y()) + T.t) - c0;
  A.col(1) = cam.project(T.R * at_depth(req.px_ref.x(), req.px_ref.y() + 1) + T.t) - c0;
  const double det = A.determinant();
  if (!(det > 0.25 && det < 4.0) || !A.allFinite()) {
    out.status = Status::kWarpDegenerate;
    return out;
  }
  // Near the identity (every patch offset within 0.3 px of an integer one, as for most frames
  // up to a few tens of centimetres from their reference) the warp is dropped: a sampling loop
  // 3x faster over the whole frame; at 0.1 px most searches took the warped loop (bench 32 ms
  // against 13 ms per frame), and the accuracy tests differ by a few points between the two.
  const bool translated =
      (A - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff() * kPatchHalf * 2 < 0.3;
  std::array<Eigen::Vector2d, kPatchArea> offsets;
  double reach = 0;
  {
    int i = 0;
    for (int dy = -kPatchHalf; dy <= kPatchHalf; ++dy)
      for (int dx = -kPatchHalf; dx <= kPatchHalf; ++dx, ++i) {
        offsets[static_cast<std::size_t>(i)] = A * Eigen::Vector2d(dx, dy);
        reach = std::max(reach, offsets[static_cast<std::size_t>(i)].cwiseAbs().maxCoeff());
      }
  }
  // The segment p_far + s * dir, s in [s0, s1], at least 4 px long, cut to where the whole
  // patch stays inside the image.
  double s0 = 0, s1 = (p_near - p_far).dot(dir);
  if (s1 - s0 < 4) {
    const double mid = 0.5 * (s0 + s1);
    s0 = mid - 2, s1 = mid + 2;
  }
  // (x: one column more, which the 8-wide rows of the translated score read)
  const double lo_x = reach + 1, hi_x = cur.width - 3 - reach;
  const double lo_y = reach + 1, hi_y = cur.height - 2 - reach;
  const auto cut = [&](double origin, double step, double lo, double hi) {
    if (std::abs(step) < 1e-12) {
      if (origin < lo || origin > hi) s1 = s0 - 1;
      return;
    }
    double a = (lo - origin) / step, b = (hi - origin) / step;
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a);
    s1 = std::min(s1, b);
  };
  cut(p_far.x(), dir.x(), lo_x, hi_x);
  cut(p_far.y(), dir.y(), lo_y, hi_y);
  if (!(s1 >= s0)) {
    out.status = Status::kOutOfView;
    return out;
  }
  const int n = std::min(p.max_steps, static_cast<int>(std::floor(s1 - s0)) + 1);
  const double step = n > 1 ? (s1 - s0) / (n - 1) : 0.0;
  PaddedPatch padded;
  if (translated) pad(*req.patch, padded);
  // Coarse to fine on long segments: every second position first, then the neighbours of the
  // two best distinct coarse peaks, then those of the winner. A ZNCC peak of a 7x7 patch is
  // wider than a pixel, so a coarse sample lies within one pixel of every peak. Positions not
  // scored hold -2 (below any score: the ambiguity test below passes over them).
  constexpr float kUnscored = -2.0f;
  thread_local std::vector<float> scores;
  scores.assign(static_cast<std::size_t>(n), kUnscored);
  int scored = 0;
  const auto score_at = [&](int i) {
    if (i < 0 || i >= n || scores[static_cast<std::size_t>(i)] != kUnscored) return;
    const Eigen::Vector2d q = p_far + (s0 + i * step) * dir;
    scores[static_cast<std::size_t>(i)] =
        translated ? zncc_translated(cur, padded, q) : zncc_at(cur, *req.patch, q, offsets);
    ++scored;
  };
  const int stride = n > 24 ? 2 : 1;
  for (int i = 0; i < n; i += stride) score_at(i);
  score_at(n - 1);
  const int excl = step > 0 ? static_cast<int>(std::ceil(2.0 / step)) : n;
  const auto argmax = [&](int skip_near) {
    int b = -1;
    for (int i = 0; i < n; ++i) {
      if (skip_near >= 0 && std::abs(i - skip_near) <= excl) continue;
      if (b < 0 || scores[static_cast<std::size_t>(i)] > scores[static_cast<std::size_t>(b)]) b = i;
    }
    return b;
  };
  if (stride > 1) {
    const int c1 = argmax(-1), c2 = argmax(c1);
    for (int c : {c1, c2}) score_at(c - 1), score_at(c + 1);
  }
  // (a neighbour scored here that beats the winner only moves the parabola's vertex, by at
  // most half a step)
  const int best = argmax(-1);
  score_at(best - 1);
  score_at(best + 1);
  const float best_score = best >= 0 ? scores[static_cast<std::size_t>(best)] : kUnscored;
  out.candidates = scored;
  out.score = best_score;
  if (best < 0 || best_score < p.min_zncc) {
    out.status = Status::kNoMatch;
    return out;
  }
  // A distinct second peak (more than 2 px away) nearly as good: repeated texture.
  for (int i = 0; i < n; ++i) {
    if (std::abs(i - best) <= excl) continue;
    if (scores[static_cast<std::size_t>(i)] > best_score - p.ambiguity_margin) {
      out.status = Status::kAmbiguous;
      return out;
    }
  }
  double s_best = s0 + best * step;
  if (best > 0 && best < n - 1) {
    const double l = scores[static_cast<std::size_t>(best - 1)], c = best_score,
                 r = scores[static_cast<std::size_t>(best + 1)];
    const double den = l - 2 * c + r;
    if (den < 0) s_best += std::clamp(0.5 * (l - r) / den, -0.5, 0.5) * step;
  }
  out.px_cur = p_far + s_best * dir;
  const Eigen::Vector3d f_cur = cam.bearing(out.px_cur.x(), out.px_cur.y());
  const double d = triangulate_range(T, req.f_ref, f_cur);
  if (!(d > 0) || !std::isfinite(d)) {
    out.status = Status::kNoMatch;
    return out;
  }
  const Eigen::Vector3d c_cur = -T.R.transpose() * T.t;
  const double pixel_angle = 2.0 * std::atan(0.5 / cam.fx);
  out.tau2 = inverse_range_variance(req.f_ref, d, c_cur, pixel_angle);
  if (!(out.tau2 > 0) || !std::isfinite(out.tau2)) {
    out.status = Status::kNoMatch;
    return out;
  }
  out.rho = 1.0 / d;
  out.status = Status::kFound;
  return out;
}

}  // namespace dfg::depth_filter
