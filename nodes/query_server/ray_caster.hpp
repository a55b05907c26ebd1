#pragma once
// Ray casting into an OctoMap tree that tells occupied, free and unknown space apart and gives
// the distance at which the ray enters a cell.
#include <octomap/OcTree.h>

#include "check_rectangle.hpp"

namespace dfg::query_server {

struct RayResult {
  bool hit = false;             ///< entered an occupied cell closer than the limit
  double hit_distance = 0;      ///< m, where it entered that cell (0 when it starts inside one)
  bool unknown = false;         ///< entered an unknown cell closer than the limit, before any hit,
                                ///< that reaches beyond `unknown_from`
  double unknown_distance = 0;  ///< m, where it entered the first such cell
};

/// Walks the cells along origin + s * direction (direction of unit length) for s < limit, cell
/// by cell (3D DDA, the traversal of octomap's castRay), and stops at the first occupied cell.
/// A cell counts when the ray enters it before `limit`. Leaving the tree's extent counts as
/// unknown space. The origin must lie inside the extent. Unknown cells the ray leaves before
/// `unknown_from` (m) do not count: space close by that the camera cannot see.
RayResult cast_ray(const octomap::OcTree& tree, const Vec& origin, const Vec& direction,
                   double limit, double unknown_from = 0);

}  // namespace dfg::query_server
