#pragma once
// Area-uniform sampling of triangle faces into points (the densification step of thesis 4.2.3).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dfg_msg/geometry.hpp"

namespace dfg::bpa {

struct SamplingResult {
  double area = 0;          ///< m^2, total area of the faces
  std::size_t samples = 0;  ///< points appended
  double spacing = 0;       ///< m, the spacing used (larger than asked when capped)
  bool capped = false;      ///< max_samples forced a coarser spacing
};

/// Appends samples of the triangles (3 vertex indices each) to `out`: a face of area A gets
/// floor(A / s^2 + u) points, u uniform in [0, 1), so the expected density is one point per s^2
/// and small faces are not rounded away; each point is uniform over its face. When the expected
/// total exceeds max_samples, s grows so that it does not. The same seed gives the same points.
SamplingResult sample_triangles(const std::vector<msg::Point3f>& vertices,
                                const std::vector<std::int32_t>& triangles, double spacing,
                                std::uint64_t seed, std::size_t max_samples,
                                std::vector<msg::Point3f>& out);

/// Area of a triangle mesh (m^2).
double mesh_area(const std::vector<msg::Point3f>& vertices,
                 const std::vector<std::int32_t>& triangles);

}  // namespace dfg::bpa
