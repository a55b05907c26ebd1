#pragma once
// The measurement step of the depth filter: for one seed, the search along its epipolar segment
// in a later frame (bounded by the seed's inverse-range interval), scored by zero-mean normalized
// cross-correlation of a 7x7 patch warped by the affine map that a fronto-parallel plane at the
// seed's current depth induces, refined to sub-pixel by a parabola, triangulated to a range, and
// given the variance of a one-pixel error (the angle construction of SVO / REMODE).
#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace dfg::depth_filter {

/// Pinhole camera without distortion (the key image gate's output model).
struct Pinhole {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  /// Unit bearing through pixel (u, v).
  Eigen::Vector3d bearing(double u, double v) const {
    return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0).normalized();
  }
  Eigen::Vector2d project(const Eigen::Vector3d& X) const {
    return {fx * X.x() / X.z() + cx, fy * X.y() / X.z() + cy};
  }
};

/// A grey image of floats, row-major (not owned).
struct GrayView {
  const float* data = nullptr;
  int width = 0, height = 0, stride = 0;  ///< stride in floats
  float at(int x, int y) const { return data[static_cast<std::ptrdiff_t>(y) * stride + x]; }
  /// Bilinear; the caller keeps (x, y) inside [0, width - 1) x [0, height - 1).
  float bilinear(double x, double y) const;
};

constexpr int kPatchHalf = 3;
constexpr int kPatchSide = 2 * kPatchHalf + 1;
constexpr int kPatchArea = kPatchSide * kPatchSide;
/// A reference patch, zero mean and unit norm (so that ZNCC is one dot product per candidate).
using Patch = std::array<float, kPatchArea>;

/// The patch around integer pixel (u, v), normalized; false where its standard deviation is
/// below `min_std` grey levels (no texture to correlate) or it leaves the image.
bool extract_patch(const GrayView& img, int u, int v, float min_std, Patch& out);

struct SearchParams {
  double min_zncc = 0.85;         ///< best score below: no match
  double ambiguity_margin = 0.1;  ///< a second peak within this of the best: ambiguous
  double min_edge_cos = 0.3;      ///< |cos| of gradient vs. epipolar direction below: skipped
  int max_steps = 200;            ///< candidate positions per search at most
  double near_z = 0.05;           ///< points closer than this to the current camera: not searched
};

struct SearchRequest {
  Eigen::Vector3d f_ref;          ///< unit bearing of the seed in the reference camera
  Eigen::Vector2d px_ref;         ///< its pixel
  Eigen::Vector2d grad_dir;       ///< unit image gradient at the seed (reference image)
  double rho_mu = 0;              ///< current mean inverse range (for the patch warp)
  double rho_lo = 0, rho_hi = 0;  ///< the inverse-range interval searched, 0 < rho_lo < rho_hi
  const Patch* patch = nullptr;
};

/// The relative pose: X_cur = R * X_ref + t.
struct RelativePose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

struct SearchResult {
  enum class Status : std::uint8_t {
    kFound,
    kBehind,          ///< the whole interval is behind (or too near) the current camera
    kOutOfView,       ///< the segment lies outside the current image
    kEdgeParallel,    ///< the seed's edge runs along the epipolar line: no constraint
    kWarpDegenerate,  ///< the patch would be scaled or sheared beyond 4x
    kNoMatch,         ///< best score below min_zncc, or the rays do not meet in front
    kAmbiguous,       ///< a second, distinct peak nearly as good
  };
  Status status = Status::kNoMatch;
  double rho = 0;   ///< measured inverse range
  double tau2 = 0;  ///< its variance (inverse range squared)
  double score = 0;
  int candidates = 0;  ///< positions scored
  Eigen::Vector2d px_cur = Eigen::Vector2d::Zero();
};

SearchResult search_epipolar(const Pinhole& cam, const GrayView& cur, const RelativePose& T_cr,
                             const SearchRequest& req, const SearchParams& p);

/// Range along f_ref of the point seen along f_ref from the reference and along f_cur from the
/// current camera (least squares over both ranges); NaN when the rays are parallel.
double triangulate_range(const RelativePose& T_cr, const Eigen::Vector3d& f_ref,
                         const Eigen::Vector3d& f_cur);

/// Variance in inverse range of a one-pixel error of the match (the angle construction of
/// SVO / REMODE): the range `d` along f_ref, `c_cur` the current camera centre in the reference
/// frame, `pixel_angle` the angle one pixel subtends.
double inverse_range_variance(const Eigen::Vector3d& f_ref, double d, const Eigen::Vector3d& c_cur,
                              double pixel_angle);

}  // namespace dfg::depth_filter
