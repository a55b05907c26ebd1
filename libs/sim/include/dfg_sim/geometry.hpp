#pragma once
// The geometry types (dfg::geometry, libs/geometry) this library is written in, named in its own
// namespace so that its code reads Vec3, not geometry::Vec3.
#include "dfg_geometry/vec3.hpp"

namespace dfg::sim {

using geometry::deg2rad;
using geometry::kPi;
using geometry::M3;
using geometry::Mat3;
using geometry::Mat3f;
using geometry::Rigid;
using geometry::rot_x;
using geometry::rot_y;
using geometry::rot_z;
using geometry::rot_zyx;
using geometry::V3;
using geometry::Vec3;
using geometry::Vec3f;
using geometry::wrap_pi;

}  // namespace dfg::sim
