#pragma once
// PLY export (binary little endian) of clouds and meshes, for MeshLab and CloudCompare.
#include <cstdint>
#include <string>
#include <vector>

#include "dfg_msg/geometry.hpp"

namespace dfg::bpa {

/// Writes the vertices (float x y z) and, when `triangles` is not empty, the faces (3 int
/// indices each). Returns "" on success, else what went wrong; never throws.
std::string write_ply(const std::string& path, const std::vector<msg::Point3f>& vertices,
                      const std::vector<std::int32_t>& triangles = {});

}  // namespace dfg::bpa
