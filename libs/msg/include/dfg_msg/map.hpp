#pragma once
// The occupancy map (thesis 5.1) as a message: an OctoMap tree serialized to bytes, so that it
// can travel between processes and hosts. This header does not depend on OctoMap; a consumer
// that wants the tree deserializes `data` with octomap::OcTree::readBinary.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dfg/message.hpp"
#include "dfg_msg/geometry.hpp"

namespace dfg::msg {

/// A snapshot of the occupancy map after one point cloud was integrated (or after a reset).
struct OccupancyMap : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.OccupancyMap";
  // stamp: the stamp of the newest cloud in the map (of the reset, for a map just cleared)

  double resolution = 0.1;  ///< m, edge of a leaf cell
  /// The bytes of an OctoMap binary tree file (.bt: text header, then the maximum-likelihood
  /// tree, 2 bits per child: free / occupied / inner / unknown), or, when the map node is asked
  /// for it (`encoding: ot`), of a full tree file (.ot: every node's log-odds). Writing them to a
  /// file gives a map octovis can open. Empty means an empty map.
  std::vector<std::uint8_t> data;
  std::int64_t occupied_cells = 0;  ///< occupied leaf cells at `resolution` (pruned nodes expanded)
  std::int64_t free_cells = 0;      ///< free leaf cells at `resolution`
  Vec3 voi_center;                  ///< m, centre of the volume of interest used for the last crop
  Vec3 voi_size;                    ///< m, its edge lengths (x, y, z in W); 0 when never cropped
  std::uint64_t clouds = 0;         ///< clouds integrated since start-up or the last reset
  std::string frame_id = "world";
};

}  // namespace dfg::msg
