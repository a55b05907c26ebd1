#pragma once
// LandmarkTracker: the visual measurement of the camera's pose in W. Corners (Shi-Tomasi) are
// tracked from frame to frame (pyramidal Lucas-Kanade, forward-backward checked); a track whose
// rays from its first and its current frame part by enough parallax is triangulated once, with
// the corrected poses of those two frames, into a landmark in W that stays fixed from then on.
// Each frame's tracked landmarks give its camera pose by PnP (RANSAC, then Gauss-Newton in the
// pose's own parameters, whose normal equations give the covariance).
//
// Why fixed landmarks: the IMU's relative motion is accurate over the second or two that a
// triangulation spans, and its drift is in the absolute pose; a landmark fixed when it is made
// holds the pose to where it was then for as long as it stays in view, which is what stops
// the drift from growing. (PTAM keeps its map points for the same reason; it refines them in
// a bundle adjustment, which is beyond this node.)
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "drift_filter.hpp"

namespace dfg::visual_correction {

/// A camera pose in W: X_w = R X_c + c.
struct CameraPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
};

/// An undistorted pinhole camera.
struct Pinhole {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Vector2d project(const Eigen::Vector3d& X_c) const {
    return {fx * X_c.x() / X_c.z() + cx, fy * X_c.y() / X_c.z() + cy};
  }
  Eigen::Vector3d ray(const Eigen::Vector2d& px) const {
    return Eigen::Vector3d((px.x() - cx) / fx, (px.y() - cy) / fy, 1.0).normalized();
  }
};

struct TrackerSettings {
  int max_tracks = 200;                      ///< tracks at most
  int min_tracks = 120;                      ///< fewer: new corners are added up to max_tracks
  double corner_quality = 0.01;              ///< Shi-Tomasi quality, relative to the best corner
  double min_corner_distance = 12;           ///< px between corners (and to existing tracks)
  int klt_window = 21;                       ///< px
  int klt_levels = 3;                        ///< pyramid levels above the image
  double max_fb_error = 1.0;                 ///< px: forward-backward tracking disagreement allowed
  double min_parallax_deg = 6.0;             ///< angle between a track's first and current ray
  double max_reprojection = 2.0;             ///< px: triangulation check and PnP inlier bound
  double min_range = 0.3, max_range = 30.0;  ///< m: landmarks outside are not made
  int min_landmarks = 12;                    ///< tracked landmarks needed for a PnP
  int min_inliers = 10;                      ///< PnP inliers needed for a measurement
  double pixel_sigma = 1.0;                  ///< px: std of a tracked corner's position
  double covariance_scale = 4.0;     ///< inflates the PnP covariance (landmark errors, see README)
  int map_size = 0;                  ///< landmarks kept after their tracks are lost (0: none)
  int relocalise_every = 5;          ///< frames between searches for them
  double relocalise_radius = 20;     ///< px around a kept landmark's predicted pixel
  int max_descriptor_distance = 50;  ///< ORB Hamming distance of a match at most
};

struct PnpMeasurement {
  CameraPose pose;
  Matrix6 covariance;  ///< over (c, phi) in W
  int landmarks = 0, inliers = 0;
  double rms_px = 0;
};

/// What one frame did (the node counts it).
struct TrackerStats {
  int tracked = 0, lost = 0, corners_added = 0, landmarks_created = 0, landmark_outliers = 0;
  int landmarks_refound = 0, landmarks_forgotten = 0;
};

class LandmarkTracker {
 public:
  explicit LandmarkTracker(const TrackerSettings& s = {});

  /// Tracks every feature from the previous frame into `gray` (8-bit).
  void track(const cv::Mat& gray, TrackerStats& stats);
  /// Finds kept landmarks that no track follows (lost earlier, back in view) again: ORB
  /// descriptors of the frame's corners near where `predicted` puts them, against each
  /// landmark's descriptor from the frame it was made in. Every `relocalise_every` calls.
  void relocalise(const cv::Mat& gray, const Pinhole& cam, const CameraPose& predicted,
                  TrackerStats& stats);
  /// The camera pose from the tracked landmarks, starting from `predicted`; none with too few
  /// landmarks or inliers. Landmarks that are outliers of the solution are dropped.
  std::optional<PnpMeasurement> measure(const Pinhole& cam, const CameraPose& predicted,
                                        TrackerStats& stats);
  /// With the frame's (corrected) pose and its covariance over (c, phi): new landmarks from
  /// tracks with parallax, new corners where tracks are few; `gray` becomes the previous frame.
  /// `time` (s) and `velocity_sigma` (m/s, the filter's uncertainty of the drift's rate) bound
  /// how wrong the relative motion since a track's first frame may be: the baseline's error,
  /// which scales a landmark's depth (and is the same for every landmark of a stretch).
  void finish(const cv::Mat& gray, const Pinhole& cam, const CameraPose& pose,
              const Matrix6& pose_cov, double time, double velocity_sigma, TrackerStats& stats);
  /// Forgets every track and landmark, kept ones too.
  void reset();

  std::size_t tracks() const { return tracks_.size(); }
  std::size_t landmarks() const;                    ///< tracked ones
  std::size_t kept() const { return map_.size(); }  ///< kept ones, tracked or not

 private:
  struct Track {
    Eigen::Vector2d px;           ///< in the current (last tracked) frame
    Eigen::Vector3d first_ray_w;  ///< unit ray of its first frame, in W
    CameraPose first_pose;        ///< that frame's pose
    double first_time = 0;        ///< s
    Eigen::Vector2d first_px;
    bool has_landmark = false;
    Eigen::Vector3d X = Eigen::Vector3d::Zero();      ///< the landmark in W
    Eigen::Matrix3d X_cov = Eigen::Matrix3d::Zero();  ///< its covariance
    std::int64_t map_id = -1;                         ///< its kept landmark, if any
  };
  struct Kept {
    std::int64_t id = 0;
    Eigen::Vector3d X;
    Eigen::Matrix3d X_cov;
    cv::Mat descriptor;  ///< 1 x 32 bytes (ORB), from the frame it was made in
  };
  void keep(const cv::Mat& gray, const std::vector<std::size_t>& made, TrackerStats& stats);
  void forget(std::int64_t id, TrackerStats& stats);
  bool triangulate(const Pinhole& cam, const CameraPose& pose, const Matrix6& pose_cov,
                   double baseline_sigma, Track& t) const;

  TrackerSettings s_;
  std::vector<Track> tracks_;
  std::deque<Kept> map_;  ///< oldest first
  std::int64_t next_id_ = 0;
  int frames_since_relocalise_ = 0;
  cv::Ptr<cv::ORB> orb_;
  std::vector<cv::Mat> prev_pyramid_;
  cv::Size prev_size_;
};

/// Gauss-Newton refinement of a camera pose in W from landmarks (with their covariances) and
/// their pixels; each residual is weighted by its own covariance, the pixel noise plus the
/// landmark's uncertainty projected into the image. Returns the information matrix over
/// (c, phi) and the RMS reprojection error. Public for its test.
Matrix6 refine_pose(const Pinhole& cam, const std::vector<Eigen::Vector3d>& X,
                    const std::vector<Eigen::Matrix3d>& X_cov,
                    const std::vector<Eigen::Vector2d>& px, double pixel_sigma, CameraPose& pose,
                    double& rms_px, int iterations = 5);

}  // namespace dfg::visual_correction
