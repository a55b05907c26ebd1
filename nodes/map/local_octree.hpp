#pragma once
// The occupancy octree of the map node: an octomap::OcTree that can be cropped to a box
// (thesis 5.1, volume of interest) and that integrates a cloud seen from several camera centres
// in one batch.
#include <octomap/OcTree.h>

#include <cstdint>
#include <vector>

namespace dfg::map {

enum class InsertMethod {
  kInsertPointCloud,  ///< octomap's insertPointCloud once per camera centre (updates inner nodes
                      ///< and prunes on every cell update)
  kBatch,             ///< computeUpdate per centre, lazy leaf updates, one updateInnerOccupancy
  kGrid,              ///< as kBatch, but the cells of a centre's rays are collected in a dense
                      ///< grid instead of hash sets, and each leaf is updated in one descent
};

struct CellCounts {
  std::int64_t occupied = 0, free = 0;  ///< leaf cells at full resolution (pruned nodes expanded)
};

class LocalOcTree : public octomap::OcTree {
 public:
  explicit LocalOcTree(double resolution) : octomap::OcTree(resolution) {}

  /// Resets every cell whose centre lies outside the axis-aligned box [lo, hi] to unknown, by
  /// deleting whole subtrees outside it (and splitting pruned nodes that straddle its border).
  /// Inner nodes on the way keep the maximum occupancy of their children. Returns the number of
  /// tree nodes removed. (octomap's deleteNode cannot do this: deleting the last child of a node
  /// leaves an empty child array that aborts later, docs/platform.md trap 1.)
  std::size_t crop(const octomap::point3d& lo, const octomap::point3d& hi);

  /// Integrates one cloud: every point as one ray from each origin, at most max_range long
  /// (longer rays are cut there and mark no end point). Per origin each cell is updated once,
  /// an end point wins over a ray passing the same cell (octomap's insertPointCloud semantics,
  /// the per-cloud model of thesis 5.1). Both methods give the same map.
  void insert_cloud(const octomap::Pointcloud& points, const std::vector<octomap::point3d>& origins,
                    double max_range, InsertMethod method);

  /// Points seen from one camera centre each (the depth filter's clouds): the same model, one
  /// ray per point from its own centre, the bundles applied one after the other.
  struct RayBundle {
    octomap::point3d origin;
    octomap::Pointcloud points;
  };
  void insert_bundles(const std::vector<RayBundle>& bundles, double max_range, InsertMethod method);

  CellCounts count_cells() const;

 private:
  std::size_t crop_node(octomap::OcTreeNode* node, unsigned depth, const unsigned lo[3],
                        const unsigned kmin[3], const unsigned kmax[3], bool& now_empty);
  std::size_t destroy(octomap::OcTreeNode* node);
  /// One centre's rays, inner nodes left to finish_insert (but for kInsertPointCloud).
  void insert_from(const octomap::Pointcloud& points, const octomap::point3d& origin,
                   double max_range, InsertMethod method);
  void finish_insert(InsertMethod method);
  void insert_grid(const octomap::Pointcloud& points, const octomap::point3d& origin,
                   double max_range);
  void update_leaf_lazy(const octomap::OcTreeKey& key, float log_odds_update);

  // kGrid scratch, kept between clouds: one mark per cell of the box the rays can reach
  std::vector<std::uint8_t> marks_;
  std::vector<octomap::OcTreeKey> free_keys_, occupied_keys_;
  octomap::KeyRay ray_;
  void count_node(const octomap::OcTreeNode* node, unsigned depth, CellCounts& c) const;
};

}  // namespace dfg::map
