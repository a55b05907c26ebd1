#pragma once
// Non-linear refinement of a relative pose on its inlier correspondences.
#include <Eigen/Core>
#include <vector>

namespace dfg::five_point {

/// Signed Sampson distance of a correspondence (normalized coordinates, z = 1) to E.
double sampson(const Eigen::Matrix3d& E, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// A prior on the relative pose (the IMU's): the refinement then minimises the truncated Sampson
/// distances plus the squared rotation angle between R and prior.R times rotation_weight^2 and the
/// squared angle between t and prior.t times direction_weight^2 (weights in Sampson units per
/// radian: pixel noise / prior standard deviation). It is a maximum a posteriori estimate: where
/// the matches constrain the pose poorly (a short baseline, far points, a narrow field of view),
/// the prior holds it instead of the rotation/translation ambiguity.
struct PosePrior {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;  // unit
  double rotation_weight = 0, direction_weight = 0;
};

/// Levenberg-Marquardt on the Sampson distances of the correspondences a_i <-> b_i, truncated
/// at `thr` (a correspondence farther than thr adds thr^2 and does not pull): refines R and
/// the unit translation t of X_2 = R X_1 + t (5 degrees of freedom). Returns the number of
/// accepted steps; R and t are only ever replaced by a pose of lower cost.
int refine_relative_pose(Eigen::Matrix3d& R, Eigen::Vector3d& t,
                         const std::vector<Eigen::Vector3d>& a,
                         const std::vector<Eigen::Vector3d>& b, double thr, int iterations,
                         const PosePrior* prior = nullptr);

/// Depths of the correspondence in both cameras (z_1 a and z_2 b, least squares); false when
/// the rays are parallel.
bool depths(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Eigen::Vector3d& a,
            const Eigen::Vector3d& b, double& z1, double& z2);

}  // namespace dfg::five_point
