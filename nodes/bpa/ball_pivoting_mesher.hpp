#pragma once
// Ball-pivoting triangles of a point set (thesis 4.2.3), computed through the alpha complex.
// This header is free of CGAL; the CGAL code lives in ball_pivoting_mesher.cpp only (it is
// expensive to compile).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dfg_msg/geometry.hpp"

namespace dfg::bpa {

struct BallPivotingResult {
  /// 3 indices into the input points per triangle; a point no triangle uses is isolated.
  std::vector<std::int32_t> triangles;
  /// Indices of the points that belong to the surface: vertices of a triangle or of a Delaunay
  /// cell inside the alpha solid (points within the noise band of a surface, under its top
  /// layer). The other points are isolated.
  std::vector<std::int32_t> connected;
  int dimension = -1;               ///< affine dimension of the input (3 for a generic cloud)
  std::size_t interior_cells = 0;   ///< Delaunay cells with circumradius <= rho
  std::size_t regular_facets = 0;   ///< alpha-shape facets between an interior and an exterior cell
  std::size_t singular_facets = 0;  ///< alpha-complex facets with no interior cell on either side
  std::size_t back_facing_facets = 0;  ///< regular facets left out: their empty side faces away
                                       ///< from every viewpoint
};

/// The triangles whose three vertices an empty ball of radius `rho` can touch: the regular and
/// singular facets of the alpha shape with alpha = rho^2 (CGAL Delaunay triangulation, exact
/// predicates). Where the points sample a surface with noise, the alpha solid is a thin slab and
/// its regular facets cover the surface twice, once from each side; with `viewpoints` (the
/// camera centres that saw the points) only the regular facets whose empty side faces at least
/// one viewpoint are kept, which covers the seen surface once. Without viewpoints all are kept.
/// All points must be finite. Triangles are oriented with their normal towards the viewpoints.
BallPivotingResult ball_pivoting_triangles(const std::vector<msg::Point3f>& points,
                                           const std::vector<msg::Vec3>& viewpoints, double rho);

}  // namespace dfg::bpa
