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
// IMU-estimated frame and the truth in the true one, compared cell by cell: the IMU drift is part
// of the measured quality, as it is of what the controller sees.
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <string>

#include "dfg/node.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"

namespace octomap {
class OcTree;
}

namespace dfg::map_quality {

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
  /// Scores a map against the truth inserted so far; false when its bytes cannot be read.
  bool score(const msg::OccupancyMap& map, Score& s, std::string& error) const;

 private:
  double max_range_, ground_y_;
  int stride_;
  int every_, score_every_;
  std::string path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<octomap::OcTree> truth_;
  long long depth_frames_ = 0, maps_ = 0, maps_seen_ = 0;
  Score sum_;
  std::deque<std::shared_ptr<const msg::Image>> pending_;     ///< depth waiting for its truth
  std::map<Nanos, std::shared_ptr<const msg::Pose>> truths_;  ///< the latest true poses by stamp
};

}  // namespace dfg::map_quality
