#include "triangulator.hpp"

#include <spdlog/logger.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <opencv2/calib3d.hpp>

namespace dfg::triangulator {
namespace {

struct Rigid {
  Eigen::Matrix3d R;  // camera -> world
  Eigen::Vector3d t;  // camera centre in world
};

Rigid rigid(const msg::Pose& p) {
  Rigid r;
  for (int i = 0; i < 9; ++i) r.R(i / 3, i % 3) = p.T.R[static_cast<std::size_t>(i)];
  r.t = {p.T.t.x, p.T.t.y, p.T.t.z};
  return r;
}

bool valid(const Rigid& p) {
  return p.R.allFinite() && p.t.allFinite() &&
         (p.R * p.R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-3 &&
         std::abs(p.R.determinant() - 1.0) < 1e-3;
}

bool camera_ok(const msg::CameraModel& c) {
  return std::isfinite(c.fx) && std::isfinite(c.fy) && c.fx > 0 && c.fy > 0 &&
         std::isfinite(c.cx) && std::isfinite(c.cy);
}

// Pixel of a point in the camera frame (z > 0), radial-tangential distortion if the model has any.
Eigen::Vector2d project(const msg::CameraModel& c, const Eigen::Vector3d& X) {
  double x = X.x() / X.z(), y = X.y() / X.z();
  if (c.distorted()) {
    const double r2 = x * x + y * y, radial = 1 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
    const double xd = x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x);
    const double yd = y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y;
    x = xd;
    y = yd;
  }
  return {c.fx * x + c.cx, c.fy * y + c.cy};
}

int width(const msg::KeyImage& k) {
  return k.image.camera.width > 0 ? k.image.camera.width : k.image.width;
}
int height(const msg::KeyImage& k) {
  return k.image.camera.height > 0 ? k.image.camera.height : k.image.height;
}

const char* counter(Verdict v) {
  switch (v) {
    case Verdict::kDegenerate:
      return "rejected_degenerate";
    case Verdict::kBehind:
      return "rejected_behind";
    case Verdict::kAngle:
      return "rejected_angle";
    case Verdict::kOutside:
      return "rejected_outside";
    case Verdict::kReprojection:
      return "rejected_reprojection";
    case Verdict::kRange:
      return "rejected_range";
    default:
      return nullptr;
  }
}

}  // namespace

void Triangulator::declare(Contract& c) {
  c.doc(
      "Triangulates the inlier matches of a refined key image pair into world points (thesis "
      "4.2.3)");
  c.input<msg::RelativePose>("relative_pose",
                             "the pair's cameras (P1 and refined P2') and matches");
  c.output<msg::PointCloud>("cloud",
                            "points in the world frame; origins = the two camera centres; "
                            "stamp = the relative pose's");
  c.param<double>("min_angle_deg", 2.0,
                  "reject points whose rays meet at less than this (thesis: 2)")
      .range(0.0, 90.0);
  c.param<double>("max_reprojection_px", 2.0,
                  "reject points reprojecting farther than this in either image")
      .range(0.01, 1e4);
  c.param<double>("max_range", 0.0,
                  "reject points farther than this (m) from both camera centres; 0: no limit")
      .range(0.0, 1e6);
  c.param<double>("min_baseline", 1e-3,
                  "camera centres closer than this (m): nothing to triangulate, dropped")
      .range(0.0, 100.0);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"dropped_bad_input", "dropped_bad_pose", "dropped_no_baseline",
                           "dropped_no_points", "points", "rejected_angle", "rejected_behind",
                           "rejected_outside", "rejected_range", "rejected_reprojection"})
    c.counter(name);
}

Triangulator::Triangulator(const Params& p)
    : min_angle_deg_(p.get<double>("min_angle_deg")),
      max_reprojection_px_(p.get<double>("max_reprojection_px")),
      max_range_(p.get<double>("max_range")),
      min_baseline_(p.get<double>("min_baseline")) {}

std::string Triangulator::triangulate(const msg::RelativePose& rp, Triangulation& out,
                                      std::string& detail) {
  const auto& m = rp.matches;
  if (!m || !m->first || !m->second || !m->first->key_image || !m->second->key_image) {
    detail = "relative pose without matches, features and key images";
    return "bad_input";
  }
  const std::size_t n = m->matches.size();
  if (!rp.inlier_mask.empty() && rp.inlier_mask.size() != n) {
    detail = std::to_string(rp.inlier_mask.size()) + " mask entries for " + std::to_string(n) +
             " matches";
    return "bad_input";
  }
  const msg::CameraModel& k1 = m->first->key_image->image.camera;
  const msg::CameraModel& k2 = m->second->key_image->image.camera;
  if (!camera_ok(k1) || !camera_ok(k2)) {
    detail = "camera model without focal length";
    return "bad_camera";
  }
  const Rigid p1 = rigid(rp.first), p2 = rigid(rp.second);
  if (!valid(p1) || !valid(p2)) {
    detail = "pose not finite or not a rotation";
    return "bad_pose";
  }
  const double baseline = (p2.t - p1.t).norm();
  if (!(baseline >= min_baseline_) || baseline <= 0) {
    detail = "baseline " + std::to_string(baseline) + " m";
    return "no_baseline";
  }

  // Work in camera 1's frame (well conditioned whatever the world coordinates): X_2 = R X_1 + t.
  const Eigen::Matrix3d R = p2.R.transpose() * p1.R;
  const Eigen::Vector3d t = p2.R.transpose() * (p1.t - p2.t);
  const Eigen::Vector3d c2 = -R.transpose() * t;  // camera 2's centre in camera 1
  out.c1 = {p1.t.x(), p1.t.y(), p1.t.z()};
  out.c2 = {p2.t.x(), p2.t.y(), p2.t.z()};
  out.points.clear();
  out.verdict.assign(n, Verdict::kNotInlier);

  const auto& kp1 = m->first->keypoints;
  const auto& kp2 = m->second->keypoints;
  index_.clear();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& mt = m->matches[k];
    if (mt.first < 0 || mt.second < 0 || static_cast<std::size_t>(mt.first) >= kp1.size() ||
        static_cast<std::size_t>(mt.second) >= kp2.size()) {
      detail = "match " + std::to_string(k) + " indexes outside the keypoints";
      return "bad_input";
    }
    if (rp.inlier_mask.empty() || rp.inlier_mask[k]) index_.push_back(static_cast<int>(k));
  }
  if (index_.empty()) {
    detail = "no inlier match";
    return "no_points";
  }

  const int N = static_cast<int>(index_.size());
  x1_.create(2, N, CV_64F);
  x2_.create(2, N, CV_64F);
  std::vector<cv::Point2d> px1(static_cast<std::size_t>(N)), px2(static_cast<std::size_t>(N));
  for (int j = 0; j < N; ++j) {
    const auto& mt = m->matches[static_cast<std::size_t>(index_[static_cast<std::size_t>(j)])];
    const auto& a = kp1[static_cast<std::size_t>(mt.first)];
    const auto& b = kp2[static_cast<std::size_t>(mt.second)];
    px1[static_cast<std::size_t>(j)] = {a.x, a.y};
    px2[static_cast<std::size_t>(j)] = {b.x, b.y};
  }
  auto normalize = [](const msg::CameraModel& c, const std::vector<cv::Point2d>& px, cv::Mat& x) {
    if (c.distorted()) {
      std::vector<cv::Point2d> u;
      cv::undistortPoints(px, u, cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1),
                          std::vector<double>{c.k1, c.k2, c.p1, c.p2, c.k3});
      for (std::size_t j = 0; j < u.size(); ++j) {
        x.at<double>(0, static_cast<int>(j)) = u[j].x;
        x.at<double>(1, static_cast<int>(j)) = u[j].y;
      }
      return;
    }
    for (std::size_t j = 0; j < px.size(); ++j) {
      x.at<double>(0, static_cast<int>(j)) = (px[j].x - c.cx) / c.fx;
      x.at<double>(1, static_cast<int>(j)) = (px[j].y - c.cy) / c.fy;
    }
  };
  normalize(k1, px1, x1_);
  normalize(k2, px2, x2_);
  cv::Matx34d P1(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0), P2;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) P2(r, c) = R(r, c);
    P2(r, 3) = t(r);
  }
  try {
    cv::triangulatePoints(P1, P2, x1_, x2_, X_);
  } catch (const cv::Exception& e) {
    detail = e.what();
    return "opencv_error";
  }
  X_.convertTo(X_, CV_64F);

  const double cos_min = std::cos(min_angle_deg_ * M_PI / 180.0);
  const double max_err2 = max_reprojection_px_ * max_reprojection_px_;
  const int w1 = width(*m->first->key_image), h1 = height(*m->first->key_image);
  const int w2 = width(*m->second->key_image), h2 = height(*m->second->key_image);
  out.points.reserve(static_cast<std::size_t>(N));
  for (int j = 0; j < N; ++j) {
    Verdict& v = out.verdict[static_cast<std::size_t>(index_[static_cast<std::size_t>(j)])];
    const double w = X_.at<double>(3, j);
    const Eigen::Vector3d X(X_.at<double>(0, j) / w, X_.at<double>(1, j) / w,
                            X_.at<double>(2, j) / w);
    if (!(std::abs(w) > 1e-12) || !X.allFinite()) {
      v = Verdict::kDegenerate;
      continue;
    }
    const Eigen::Vector3d X2 = R * X + t;
    if (X.z() <= 0 || X2.z() <= 0) {
      v = Verdict::kBehind;
      continue;
    }
    const Eigen::Vector3d r2 = X - c2;
    if (X.dot(r2) > cos_min * X.norm() * r2.norm()) {  // angle between the rays < min_angle
      v = Verdict::kAngle;
      continue;
    }
    const Eigen::Vector2d u1 = project(k1, X), u2 = project(k2, X2);
    if (!(u1.x() >= 0 && u1.x() < w1 && u1.y() >= 0 && u1.y() < h1 && u2.x() >= 0 && u2.x() < w2 &&
          u2.y() >= 0 && u2.y() < h2)) {
      v = Verdict::kOutside;
      continue;
    }
    const auto& a = px1[static_cast<std::size_t>(j)];
    const auto& b = px2[static_cast<std::size_t>(j)];
    if ((u1 - Eigen::Vector2d(a.x, a.y)).squaredNorm() > max_err2 ||
        (u2 - Eigen::Vector2d(b.x, b.y)).squaredNorm() > max_err2) {
      v = Verdict::kReprojection;
      continue;
    }
    if (max_range_ > 0 && std::min(X.norm(), r2.norm()) > max_range_) {
      v = Verdict::kRange;
      continue;
    }
    v = Verdict::kKept;
    const Eigen::Vector3d Xw = p1.R * X + p1.t;
    out.points.push_back(
        {static_cast<float>(Xw.x()), static_cast<float>(Xw.y()), static_cast<float>(Xw.z())});
  }
  if (out.points.empty()) {
    detail = "all " + std::to_string(N) + " inlier matches rejected";
    return "no_points";
  }
  return "";
}

void Triangulator::process(Context& ctx) {
  auto rp = ctx.input<msg::RelativePose>("relative_pose");
  if (!rp) return;
  Triangulation tri;
  std::string detail;
  const std::string why = triangulate(*rp, tri, detail);
  for (Verdict v : tri.verdict)
    if (const char* c = counter(v)) ctx.count(c);
  if (!why.empty()) {
    ctx.count("dropped_" + why);
    ctx.log().warn("relative pose at stamp {}: dropped, {} ({})", rp->stamp, why, detail);
    return;
  }
  ctx.count("points", static_cast<std::int64_t>(tri.points.size()));
  msg::PointCloud cloud;
  cloud.stamp = rp->stamp;
  cloud.points = std::move(tri.points);
  cloud.origins = {tri.c1, tri.c2};
  ctx.publish("cloud", std::move(cloud));
}

}  // namespace dfg::triangulator

DFG_NODE(dfg::triangulator::Triangulator, "triangulator")
