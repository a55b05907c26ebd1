#pragma once
// The collision-check rectangle of thesis 5.1 (figure 5.7): a rectangle through the drone's
// camera centre, turned by alpha (yaw) and beta (pitch) from the viewing direction, sampled at
// equal spacing; rays leave every sample along the rectangle's normal.
#include <array>
#include <vector>

#include "dfg_msg/geometry.hpp"

namespace dfg::query_server {

using Vec = std::array<double, 3>;

/// Which frame alpha and beta turn from.
enum class RectangleFrame {
  kCamera,  ///< the camera's own axes (x right, y down, z forward), tilts with the drone
  kLevel,   ///< the camera's heading only: forward levelled in W, up = -y of W (W is the camera
            ///< frame at start-up, so its y axis points down when the drone started level)
};

struct CheckRectangle {
  Vec centre{};             ///< the camera centre in W
  Vec direction{};          ///< unit normal: where the rays go
  Vec width_axis{};         ///< unit, along the rectangle's width (to the right of `direction`)
  Vec height_axis{};        ///< unit, along its height (up)
  std::vector<Vec> starts;  ///< ray start points, row by row
};

/// In the chosen frame, with f forward (z), r right (x) and u up (-y):
///   direction   = cos(beta) (cos(alpha) f - sin(alpha) r) + sin(beta) u
///   width_axis  = cos(alpha) r + sin(alpha) f
///   height_axis = cos(beta) u - sin(beta) (cos(alpha) f - sin(alpha) r)
/// so alpha > 0 turns the rays to the left (alpha = 90 deg looks along -x of the camera), beta > 0
/// turns them up (beta = 90 deg looks along -y). The width is split into round(width / spacing)
/// columns and the height into round(height / spacing) rows (at least one each); a ray starts at
/// the centre of each cell: 10 x 5 = 50 rays for 1.0 x 0.5 m at 0.1 m.
CheckRectangle check_rectangle(const msg::Transform& camera_in_world, double alpha, double beta,
                               double width, double height, double spacing, RectangleFrame frame);

}  // namespace dfg::query_server
