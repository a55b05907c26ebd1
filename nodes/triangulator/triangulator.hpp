#pragma once
// The "triangulator" node: 3D points from a refined key image pair (thesis 4.2.3).
#include <opencv2/core.hpp>
#include <vector>

#include "dfg/node.hpp"
#include "dfg_msg/vision.hpp"

namespace dfg::triangulator {

/// What happened to one match.
enum class Verdict : std::uint8_t {
  kKept,
  kNotInlier,     ///< not marked in RelativePose::inlier_mask: never triangulated
  kDegenerate,    ///< no finite point (rays parallel or numerically broken)
  kBehind,        ///< behind either camera
  kAngle,         ///< triangulation angle below min_angle_deg
  kOutside,       ///< does not project inside both images
  kReprojection,  ///< reprojection error above max_reprojection_px in either image
  kRange,         ///< farther than max_range from both camera centres
};

struct Triangulation {
  std::vector<msg::Point3f> points;  ///< world frame, kept matches in match order
  std::vector<Verdict> verdict;      ///< per entry of matches->matches
  msg::Vec3 c1, c2;                  ///< camera centres (world)
};

/// Triangulates the inlier matches of a RelativePose from its first and (refined) second
/// camera with cv::triangulatePoints, then rejects points by angle, cheirality, image bounds,
/// reprojection error and range, each counted.
class Triangulator final : public Node {
 public:
  static void declare(Contract& c);
  explicit Triangulator(const Params& p);
  void process(Context& ctx) override;

  /// The core of process(): returns "" on success, else the drop reason (and `detail`).
  std::string triangulate(const msg::RelativePose& rp, Triangulation& out, std::string& detail);

 private:
  double min_angle_deg_, max_reprojection_px_, max_range_, min_baseline_;
  std::vector<int> index_;
  cv::Mat x1_, x2_, X_;
};

}  // namespace dfg::triangulator
