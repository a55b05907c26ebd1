#pragma once
// map_quality: how well the map shows the world (evaluation, experiment 7 of docs/evaluation.md).
//
// The truth is what the same OctoMap would hold with a perfect depth sensor: the simulator's
// true depth images (drone_source `depth`, publish_depth: true) inserted at the true camera
// poses (`ground_truth`) up to `max_range`, at the map's resolution. At every map message,
// inside the map's own volume of interest (its voi_center / voi_size):
//   recall       share of the truly occupied cells that the map marks occupied
//   false share  share of the map's occupied cells that are truly free (observed free by the
//                true depth rays); cells the truth never observed are counted apart
// each also with a one-cell tolerance (a neighbour within +-1 cell counts). The map lives in the
// estimated frame and the truth in the true one. `frame: world` compares them cell by cell, so
// the pose's whole drift since the start is part of the score. `frame: drone` first moves the map
// by the pose's error at the map's stamp (the estimated pose, input `estimate`, onto the true
// one): the map as it stands around the drone, which is what the controller's checks see, since
// it asks along the estimated pose; drift that the map and the pose share drops out, what the
// pose drifted between a cell's insertion and now stays in.
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <string>

#include <octomap/octomap_types.h>
#include <Eigen/Core>

#include "dfg/node.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"

namespace octomap {
class OcTree;
}

namespace dfg::map_quality {

/// x -> R x + t: the estimated frame onto the true one at a map's stamp.
struct FrameError {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  /// From the estimated and the true camera pose at the same instant (X_w = R X_c + t each).
  static FrameError between(const msg::Pose& estimate, const msg::Pose& truth);
  octomap::point3d apply(const octomap::point3d& p) const;
  octomap::point3d inverse(const octomap::point3d& p) const;
};

struct Score {
  long long truth_occupied = 0, recalled = 0, recalled_tolerant = 0;
  long long map_occupied = 0, truly_free = 0, truly_free_tolerant = 0, unobserved = 0;
};

class MapQuality final : public Node {
 public:
  static void declare(Contract& c);
  explicit MapQuality(const Params& p);
  ~MapQuality() override;
  void start(Context& ctx) override;
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

  /// Inserts one true depth image (kDepth32F, z-depth in m, 0 = nothing) seen from `pose`.
  void insert_truth(const msg::Image& depth, const msg::Pose& pose);
  /// Scores a map against the truth inserted so far; false when its bytes cannot be read. With
  /// `error_at_map`, the map is first moved onto the truth by it (`frame: drone`).
  bool score(const msg::OccupancyMap& map, Score& s, std::string& error,
             const FrameError* error_at_map = nullptr) const;

 private:
  double max_range_, ground_y_;
  int stride_;
  int every_, score_every_;
  bool drone_frame_;
  std::string path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<octomap::OcTree> truth_;
  long long depth_frames_ = 0, maps_ = 0, maps_seen_ = 0;
  Score sum_;
  std::deque<std::shared_ptr<const msg::Image>> pending_;        ///< depth waiting for its truth
  std::map<Nanos, std::shared_ptr<const msg::Pose>> truths_;     ///< the latest true poses by stamp
  std::map<Nanos, std::shared_ptr<const msg::Pose>> estimates_;  ///< the latest estimated poses
  /// The pose error at a map's stamp (the newest estimate at or before it, the truth at the
  /// estimate's stamp); false when either is missing.
  bool error_at(Nanos stamp, FrameError& e, std::string& why) const;
};

}  // namespace dfg::map_quality
