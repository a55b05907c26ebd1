#include "landmark_tracker.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace dfg::visual_correction {

namespace {
constexpr double kPi = 3.14159265358979323846;

cv::Point2f to_cv(const Eigen::Vector2d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y())};
}
}  // namespace

LandmarkTracker::LandmarkTracker(const TrackerSettings& s)
    : s_(s), orb_(cv::ORB::create(500, 1.2f, 1)) {}

void LandmarkTracker::reset() {
  tracks_.clear();
  map_.clear();
  prev_pyramid_.clear();
  prev_size_ = cv::Size();
}

std::size_t LandmarkTracker::landmarks() const {
  return static_cast<std::size_t>(
      std::count_if(tracks_.begin(), tracks_.end(), [](const Track& t) { return t.has_landmark; }));
}

void LandmarkTracker::track(const cv::Mat& gray, TrackerStats& stats) {
  if (tracks_.empty() || prev_pyramid_.empty() || prev_size_ != gray.size()) {
    stats.lost += static_cast<int>(tracks_.size());
    tracks_.clear();
    return;
  }
  const cv::Size win(s_.klt_window, s_.klt_window);
  std::vector<cv::Mat> pyramid;
  // Level 0 copied (not reused): the frame's buffer belongs to its message.
  cv::buildOpticalFlowPyramid(gray, pyramid, win, s_.klt_levels, true, cv::BORDER_REFLECT_101,
                              cv::BORDER_CONSTANT, false);
  std::vector<cv::Point2f> p0, p1, back;
  p0.reserve(tracks_.size());
  for (const auto& t : tracks_) p0.push_back(to_cv(t.px));
  std::vector<unsigned char> ok1, ok2;
  std::vector<float> err;
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.03);
  cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid, p0, p1, ok1, err, win, s_.klt_levels, term);
  // Backwards from where each landed: a corner that does not come back to where it started
  // slid along an edge or onto another surface.
  back = p0;
  cv::calcOpticalFlowPyrLK(pyramid, prev_pyramid_, p1, back, ok2, err, win, s_.klt_levels, term,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  const double max_fb2 = s_.max_fb_error * s_.max_fb_error;
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const cv::Point2f d = back[i] - p0[i];
    const bool inside =
        p1[i].x >= 0 && p1[i].y >= 0 && p1[i].x <= gray.cols - 1 && p1[i].y <= gray.rows - 1;
    if (ok1[i] && ok2[i] && inside && d.dot(d) <= max_fb2) {
      tracks_[i].px = {p1[i].x, p1[i].y};
      kept.push_back(tracks_[i]);
    } else {
      ++stats.lost;
    }
  }
  tracks_.swap(kept);
  stats.tracked = static_cast<int>(tracks_.size());
  prev_pyramid_.swap(pyramid);  // finish() keeps it for the next frame
}

Matrix6 refine_pose(const Pinhole& cam, const std::vector<Eigen::Vector3d>& X,
                    const std::vector<Eigen::Matrix3d>& X_cov,
                    const std::vector<Eigen::Vector2d>& px, double pixel_sigma, CameraPose& pose,
                    double& rms_px, int iterations) {
  const Eigen::Matrix2d pixel_cov = Eigen::Matrix2d::Identity() * pixel_sigma * pixel_sigma;
  Matrix6 JtJ = Matrix6::Zero();
  for (int it = 0; it <= iterations; ++it) {
    JtJ.setZero();
    Vector6 Jte = Vector6::Zero();
    double sq = 0;
    int n = 0;
    const Eigen::Matrix3d Rt = pose.R.transpose();
    for (std::size_t i = 0; i < X.size(); ++i) {
      const Eigen::Vector3d d = X[i] - pose.c;
      const Eigen::Vector3d Xc = Rt * d;
      if (Xc.z() <= 1e-6) continue;
      const Eigen::Vector2d e = cam.project(Xc) - px[i];
      Eigen::Matrix<double, 2, 3> dproj;
      const double iz = 1.0 / Xc.z();
      dproj << cam.fx * iz, 0, -cam.fx * Xc.x() * iz * iz, 0, cam.fy * iz,
          -cam.fy * Xc.y() * iz * iz;
      // X_c = R^T (X - c) with R = Exp(dphi) R^, c = c^ + dc:
      // dX_c/ddc = -R^T, dX_c/ddphi = R^T [X - c]x.
      Eigen::Matrix<double, 3, 6> dX;
      dX.leftCols<3>() = -Rt;
      dX.rightCols<3>() = Rt * skew(d);
      const Eigen::Matrix<double, 2, 6> J = dproj * dX;
      const Eigen::Matrix<double, 2, 3> JX = dproj * Rt;  // d pixel / d landmark
      const Eigen::Matrix2d W = (pixel_cov + JX * X_cov[i] * JX.transpose()).inverse();
      JtJ += J.transpose() * W * J;
      Jte += J.transpose() * W * e;
      sq += e.squaredNorm();
      ++n;
    }
    rms_px = n > 0 ? std::sqrt(sq / n) : INFINITY;
    if (it == iterations || n < 3) break;
    const Vector6 delta = -JtJ.ldlt().solve(Jte);
    if (!delta.allFinite()) break;
    pose.c += delta.head<3>();
    pose.R = exp_so3(delta.tail<3>()) * pose.R;
    if (delta.norm() < 1e-9) {
      // converged: one more pass for the information at the solution
      iterations = it + 1;
    }
  }
  return JtJ;
}

std::optional<PnpMeasurement> LandmarkTracker::measure(const Pinhole& cam,
                                                       const CameraPose& predicted,
                                                       TrackerStats& stats) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (tracks_[i].has_landmark) idx.push_back(i);
  if (static_cast<int>(idx.size()) < s_.min_landmarks) return std::nullopt;
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (std::size_t i : idx) {
    const auto& t = tracks_[i];
    obj.emplace_back(t.X.x(), t.X.y(), t.X.z());
    img.emplace_back(t.px.x(), t.px.y());
  }
  // OpenCV's PnP solves for the world-to-camera transform: R_cw = R^T, t_cw = -R^T c.
  const Eigen::Matrix3d Rcw = predicted.R.transpose();
  const Eigen::Vector3d tcw = -Rcw * predicted.c;
  cv::Mat Rcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Rcv.at<double>(r, c) = Rcw(r, c);
  cv::Mat rvec, tvec = (cv::Mat_<double>(3, 1) << tcw.x(), tcw.y(), tcw.z());
  cv::Rodrigues(Rcv, rvec);
  const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  std::vector<int> inliers;
  const bool ok = cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, true, 100,
                                     static_cast<float>(s_.max_reprojection), 0.99, inliers,
                                     cv::SOLVEPNP_ITERATIVE);
  if (!ok || static_cast<int>(inliers.size()) < s_.min_inliers) return std::nullopt;
  cv::Rodrigues(rvec, Rcv);
  Eigen::Matrix3d Rcw_est;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Rcw_est(r, c) = Rcv.at<double>(r, c);
  PnpMeasurement m;
  m.pose.R = Rcw_est.transpose();
  m.pose.c =
      -m.pose.R * Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  std::vector<Eigen::Vector3d> X;
  std::vector<Eigen::Matrix3d> X_cov;
  std::vector<Eigen::Vector2d> px;
  for (int k : inliers) {
    const auto& t = tracks_[idx[static_cast<std::size_t>(k)]];
    X.push_back(t.X);
    X_cov.push_back(t.X_cov);
    px.push_back(t.px);
  }
  const Matrix6 info = refine_pose(cam, X, X_cov, px, s_.pixel_sigma, m.pose, m.rms_px);
  const Eigen::LDLT<Matrix6> ldlt(info);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !std::isfinite(m.rms_px))
    return std::nullopt;
  m.covariance = ldlt.solve(Matrix6::Identity()) * s_.covariance_scale;
  if (!m.covariance.allFinite()) return std::nullopt;
  m.covariance = 0.5 * (m.covariance + m.covariance.transpose());
  // Landmarks the solution does not explain are dropped: a track that slid, or a landmark made
  // from one that had (kept no longer either), or one found again in the wrong place.
  const Eigen::Matrix3d Rt = m.pose.R.transpose();
  std::vector<bool> drop(tracks_.size(), false);
  for (std::size_t i : idx) {
    const Eigen::Vector3d Xc = Rt * (tracks_[i].X - m.pose.c);
    if (Xc.z() <= 0 || (cam.project(Xc) - tracks_[i].px).norm() > s_.max_reprojection) {
      drop[i] = true;
      ++stats.landmark_outliers;
      forget(tracks_[i].map_id, stats);
    } else {
      ++m.inliers;
    }
  }
  m.landmarks = static_cast<int>(idx.size());
  std::size_t w = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (!drop[i]) tracks_[w++] = tracks_[i];
  tracks_.resize(w);
  if (m.inliers < s_.min_inliers) return std::nullopt;
  return m;
}

bool LandmarkTracker::triangulate(const Pinhole& cam, const CameraPose& pose,
                                  const Matrix6& pose_cov, double baseline_sigma, Track& t) const {
  const Eigen::Vector3d b1 = t.first_ray_w;
  const Eigen::Vector3d b2 = pose.R * cam.ray(t.px);
  const double cos_angle = std::clamp(b1.dot(b2), -1.0, 1.0);
  const double parallax = std::acos(cos_angle);
  if (parallax < s_.min_parallax_deg * kPi / 180.0) return false;
  // Midpoint of the two rays' closest points: c1 + s1 b1 ~ c2 + s2 b2.
  const Eigen::Vector3d c1 = t.first_pose.c, c2 = pose.c;
  Eigen::Matrix2d A;
  A << b1.dot(b1), -b1.dot(b2), b1.dot(b2), -b2.dot(b2);
  const Eigen::Vector2d rhs((c2 - c1).dot(b1), (c2 - c1).dot(b2));
  const Eigen::Vector2d s = A.fullPivLu().solve(rhs);
  if (!s.allFinite() || s.x() <= 0 || s.y() <= 0) return false;
  const Eigen::Vector3d X = 0.5 * (c1 + s.x() * b1 + c2 + s.y() * b2);
  const auto seen_well = [&](const CameraPose& p, const Eigen::Vector2d& seen) {
    const Eigen::Vector3d Xc = p.R.transpose() * (X - p.c);
    return Xc.z() >= s_.min_range && Xc.norm() <= s_.max_range &&
           (cam.project(Xc) - seen).norm() <= s_.max_reprojection;
  };
  if (!seen_well(t.first_pose, t.first_px) || !seen_well(pose, t.px)) return false;
  t.X = X;
  // Its uncertainty: where the camera was and how it was turned (the filter's, at this frame:
  // X moves by dc - [X - c]x dphi), the ray's direction
  // (a pixel's noise at the landmark's distance) and, along the ray, the depth that the
  // parallax gives (d sigma_angle / sin(parallax), both rays' noise: sqrt 2) and the error of
  // the baseline it was triangulated over (d sigma_b / b).
  const double d = s.y(), sigma_angle = s_.pixel_sigma / cam.fx;
  const double lateral = d * sigma_angle;
  const double baseline = std::max((c2 - c1).norm(), 1e-6);
  const double along =
      std::hypot(std::sqrt(2.0) * lateral / std::sin(parallax), d * baseline_sigma / baseline);
  const Eigen::Matrix3d bb = b2 * b2.transpose();
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() = Eigen::Matrix3d::Identity();
  J.rightCols<3>() = -skew(X - c2);
  t.X_cov = J * pose_cov * J.transpose() + along * along * bb +
            lateral * lateral * (Eigen::Matrix3d::Identity() - bb);
  t.has_landmark = true;
  return true;
}

void LandmarkTracker::finish(const cv::Mat& gray, const Pinhole& cam, const CameraPose& pose,
                             const Matrix6& pose_cov, double time, double velocity_sigma,
                             TrackerStats& stats) {
  std::vector<std::size_t> made;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (!t.has_landmark &&
        triangulate(cam, pose, pose_cov, velocity_sigma * std::max(0.0, time - t.first_time), t)) {
      ++stats.landmarks_created;
      made.push_back(i);
    }
  }
  keep(gray, made, stats);
  if (prev_pyramid_.empty() || prev_size_ != gray.size() || tracks_.empty())
    cv::buildOpticalFlowPyramid(gray, prev_pyramid_, cv::Size(s_.klt_window, s_.klt_window),
                                s_.klt_levels, true, cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT,
                                false);
  prev_size_ = gray.size();
  if (static_cast<int>(tracks_.size()) >= s_.min_tracks) return;
  // New corners away from the tracks there are.
  cv::Mat mask(gray.size(), CV_8U, cv::Scalar(255));
  const int r = static_cast<int>(std::lround(s_.min_corner_distance));
  for (const auto& t : tracks_) cv::circle(mask, to_cv(t.px), r, cv::Scalar(0), -1);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray, corners, s_.max_tracks - static_cast<int>(tracks_.size()),
                          s_.corner_quality, s_.min_corner_distance, mask);
  for (const auto& p : corners) {
    Track t;
    t.px = {p.x, p.y};
    t.first_px = t.px;
    t.first_pose = pose;
    t.first_time = time;
    t.first_ray_w = pose.R * cam.ray(t.px);
    tracks_.push_back(t);
    ++stats.corners_added;
  }
}

void LandmarkTracker::forget(std::int64_t id, TrackerStats& stats) {
  if (id < 0) return;
  for (auto it = map_.begin(); it != map_.end(); ++it)
    if (it->id == id) {
      map_.erase(it);
      ++stats.landmarks_forgotten;
      return;
    }
}

void LandmarkTracker::keep(const cv::Mat& gray, const std::vector<std::size_t>& made,
                           TrackerStats& stats) {
  if (s_.map_size <= 0 || made.empty()) return;
  std::vector<cv::KeyPoint> kps;
  for (std::size_t i : made) {
    cv::KeyPoint k(to_cv(tracks_[i].px), 31.0f);
    k.class_id = static_cast<int>(i);
    kps.push_back(k);
  }
  cv::Mat desc;
  orb_->compute(gray, kps, desc);  // drops keypoints too near the border for a descriptor
  for (int r = 0; r < desc.rows; ++r) {
    Track& t = tracks_[static_cast<std::size_t>(kps[static_cast<std::size_t>(r)].class_id)];
    t.map_id = next_id_++;
    map_.push_back(Kept{t.map_id, t.X, t.X_cov, desc.row(r).clone()});
  }
  while (static_cast<int>(map_.size()) > s_.map_size) {
    // The oldest goes; a track that still follows it keeps its landmark, untied.
    for (auto& t : tracks_)
      if (t.map_id == map_.front().id) t.map_id = -1;
    map_.pop_front();
    ++stats.landmarks_forgotten;
  }
}

void LandmarkTracker::relocalise(const cv::Mat& gray, const Pinhole& cam,
                                 const CameraPose& predicted, TrackerStats& stats) {
  if (s_.map_size <= 0 || map_.empty() || ++frames_since_relocalise_ < s_.relocalise_every) return;
  frames_since_relocalise_ = 0;
  std::vector<std::int64_t> tracked;
  for (const auto& t : tracks_)
    if (t.map_id >= 0) tracked.push_back(t.map_id);
  std::sort(tracked.begin(), tracked.end());
  // Kept landmarks not followed, in front of the camera and inside the image (with the
  // descriptor's border) where the predicted pose puts them.
  const Eigen::Matrix3d Rt = predicted.R.transpose();
  constexpr double kBorder = 16;
  std::vector<std::pair<const Kept*, Eigen::Vector2d>> wanted;
  for (const auto& k : map_) {
    if (std::binary_search(tracked.begin(), tracked.end(), k.id)) continue;
    const Eigen::Vector3d Xc = Rt * (k.X - predicted.c);
    if (Xc.z() < s_.min_range || Xc.norm() > s_.max_range) continue;
    const Eigen::Vector2d px = cam.project(Xc);
    if (px.x() < kBorder || px.y() < kBorder || px.x() > gray.cols - 1 - kBorder ||
        px.y() > gray.rows - 1 - kBorder)
      continue;
    wanted.emplace_back(&k, px);
  }
  if (wanted.empty()) return;
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray, corners, 400, s_.corner_quality, 5);
  std::vector<cv::KeyPoint> kps;
  for (const auto& c : corners) kps.emplace_back(c, 31.0f);
  cv::Mat desc;
  orb_->compute(gray, kps, desc);
  if (desc.empty()) return;
  // Best and second best corner within the radius; a match must be clearly the best (ratio
  // 0.8) and near enough in Hamming distance. A corner goes to one landmark at most.
  std::vector<int> owner(kps.size(), -1);
  std::vector<int> owner_dist(kps.size(), 1 << 30);
  std::vector<int> match(wanted.size(), -1);
  const double r2 = s_.relocalise_radius * s_.relocalise_radius;
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    int best = -1, d1 = 1 << 30, d2 = 1 << 30;
    for (std::size_t c = 0; c < kps.size(); ++c) {
      const double dx = kps[c].pt.x - wanted[w].second.x(), dy = kps[c].pt.y - wanted[w].second.y();
      if (dx * dx + dy * dy > r2) continue;
      const int d = static_cast<int>(
          cv::norm(wanted[w].first->descriptor, desc.row(static_cast<int>(c)), cv::NORM_HAMMING));
      if (d < d1) {
        d2 = d1;
        d1 = d;
        best = static_cast<int>(c);
      } else if (d < d2) {
        d2 = d;
      }
    }
    if (best < 0 || d1 > s_.max_descriptor_distance || (d2 < (1 << 30) && d1 >= 0.8 * d2)) continue;
    const auto b = static_cast<std::size_t>(best);
    if (d1 < owner_dist[b]) {
      if (owner[b] >= 0) match[static_cast<std::size_t>(owner[b])] = -1;
      owner[b] = static_cast<int>(w);
      owner_dist[b] = d1;
      match[w] = best;
    }
  }
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    if (match[w] < 0) continue;
    const cv::Point2f p = kps[static_cast<std::size_t>(match[w])].pt;
    const Eigen::Vector2d px(p.x, p.y);
    // Not on top of a track there is (the same corner followed already).
    bool near = false;
    for (const auto& t : tracks_)
      if ((t.px - px).squaredNorm() < 9.0) near = true;
    if (near) continue;
    Track t;
    t.px = t.first_px = px;
    t.first_pose = predicted;
    t.first_ray_w = predicted.R * cam.ray(px);
    t.has_landmark = true;
    t.X = wanted[w].first->X;
    t.X_cov = wanted[w].first->X_cov;
    t.map_id = wanted[w].first->id;
    tracks_.push_back(t);
    ++stats.landmarks_refound;
  }
}

}  // namespace dfg::visual_correction
