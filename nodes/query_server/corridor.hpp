#pragma once
// The corridor check (beyond the thesis' rectangle of rays): every cell of the map in the
// cylinder that the drone's body sweeps, radius r (its radius plus a margin) around the line
// from the drone along the asked direction, up to d_crit. A ray every 0.1 m of a 1 x 0.5 m
// rectangle hits a 5 cm pole with one column of ten; here a single occupied cell is found.
//
// Cells, not samples: the cells of the cylinder's bounding box are visited by key, and one
// counts when its centre lies within r plus half the cell's diagonal of the axis and between
// -half a diagonal and d_crit plus half a diagonal along it, i.e. when it may touch the
// cylinder (conservative: a cell just outside may count, none inside is missed). The map is
// OctoMap's; its distance map (dynamicEDT3D) answers "how far is the nearest obstacle from a
// point" but not "which cells lie in this cylinder, and how sure is the map of each", which is
// what a stop decision needs, and it would be rebuilt for every new map.
#include <octomap/OcTree.h>

#include <cstdint>

#include "check_rectangle.hpp"

namespace dfg::query_server {

struct CorridorResult {
  std::int32_t cells = 0;          ///< cells that count
  std::int32_t occupied = 0;       ///< of them occupied (the map's threshold)
  std::int32_t unknown = 0;        ///< of them never observed, from `unknown_from` on
  std::int32_t far_cells = 0;      ///< cells from `unknown_from` on (all when it is 0)
  double nearest_distance = 0;     ///< m along the axis to the near side of the nearest occupied
  double nearest_probability = 0;  ///< its occupancy probability (0: not known)
  std::int32_t nearest_observations = 0;  ///< hits its log-odds amounts to, at least (0: not known)
  double free_distance =
      0;  ///< m: the near side of the nearest unknown or occupied cell, or d_crit
  /// m: the near side of the min_cells-th nearest occupied cell (0: fewer are occupied)
  double block_distance = 0;
};

/// The corridor from `start` along the unit `direction`, `length` long, of `radius`. Cells of
/// the box outside the tree's extent count as unknown. `log_odds`: the tree holds the map's
/// log-odds (then the nearest cell's probability and observations are reported); a tree read
/// from a binary (.bt) map, as the map message carries it, holds maximum-likelihood cells only
/// (occupied at the clamping maximum), and both stay 0: not known. Unknown cells whose far side
/// along the axis is nearer than `unknown_from` (m) are not counted as unknown (space close by
/// that the camera cannot see); they still end the free distance. `min_cells`: which occupied
/// cell, counted from the nearest, sets `block_distance` (a controller that needs that many
/// cells to call the corridor blocked takes the obstacle to be that far, not at a lone nearer
/// cell).
CorridorResult check_corridor(const octomap::OcTree& tree, const Vec& start, const Vec& direction,
                              double length, double radius, bool log_odds, double unknown_from = 0,
                              int min_cells = 1);

/// How many cells check_corridor visits (the bounding box's), to refuse a query before it runs.
double corridor_box_cells(const octomap::OcTree& tree, const Vec& start, const Vec& direction,
                          double length, double radius);

}  // namespace dfg::query_server
