#include "corridor.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dfg::query_server {
namespace {

struct Box {
  double lo[3], hi[3];
};

// The corridor's bounding box: the axis's end points widened by radius plus half a cell's
// diagonal, the farthest a counted cell's centre may be from the axis.
Box bounds(const octomap::OcTree& tree, const Vec& start, const Vec& direction, double length,
           double radius) {
  const double reach = radius + tree.getResolution() * std::sqrt(3.0) / 2;
  Box b;
  for (int a = 0; a < 3; ++a) {
    const double end = start[a] + direction[a] * length;
    b.lo[a] = std::min(start[a], end) - reach;
    b.hi[a] = std::max(start[a], end) + reach;
  }
  return b;
}

}  // namespace

double corridor_box_cells(const octomap::OcTree& tree, const Vec& start, const Vec& direction,
                          double length, double radius) {
  const double res = tree.getResolution();
  const Box b = bounds(tree, start, direction, length, radius);
  double n = 1;
  for (int a = 0; a < 3; ++a) n *= std::ceil((b.hi[a] - b.lo[a]) / res) + 1;
  return n;
}

CorridorResult check_corridor(const octomap::OcTree& tree, const Vec& start, const Vec& direction,
                              double length, double radius, bool log_odds, double unknown_from,
                              int min_cells) {
  CorridorResult r;
  std::vector<double> near_sides;  // of the occupied cells, for block_distance
  const double res = tree.getResolution();
  const double half_diag = res * std::sqrt(3.0) / 2;
  const Box b = bounds(tree, start, direction, length, radius);
  const double hit_log = tree.getProbHitLog();
  r.free_distance = length;
  double nearest = -1;
  // cell centres in the box, as OctoMap places them: (floor(x / res) + 0.5) res per axis
  auto index = [res](double x) { return static_cast<long>(std::floor(x / res)); };
  auto centre = [res](long i) { return (static_cast<double>(i) + 0.5) * res; };
  for (long i = index(b.lo[0]); i <= index(b.hi[0]); ++i)
    for (long j = index(b.lo[1]); j <= index(b.hi[1]); ++j)
      for (long k = index(b.lo[2]); k <= index(b.hi[2]); ++k) {
        const double x = centre(i), y = centre(j), z = centre(k);
        const double px = x - start[0], py = y - start[1], pz = z - start[2];
        const double s = px * direction[0] + py * direction[1] + pz * direction[2];
        if (s < -half_diag || s > length + half_diag) continue;
        const double ex = px - s * direction[0], ey = py - s * direction[1],
                     ez = pz - s * direction[2];
        if (ex * ex + ey * ey + ez * ez > (radius + half_diag) * (radius + half_diag)) continue;
        ++r.cells;
        const double near_side = std::max(0.0, s - res / 2);
        const bool far = unknown_from <= 0 || s + res / 2 > unknown_from;
        if (far) ++r.far_cells;
        octomap::OcTreeKey key;
        const octomap::OcTreeNode* node =
            tree.coordToKeyChecked(x, y, z, key) ? tree.search(key) : nullptr;
        if (!node) {
          if (far) ++r.unknown;
          r.free_distance = std::min(r.free_distance, near_side);
          continue;
        }
        if (!tree.isNodeOccupied(node)) continue;
        ++r.occupied;
        near_sides.push_back(near_side);
        r.free_distance = std::min(r.free_distance, near_side);
        if (nearest < 0 || near_side < nearest) {
          nearest = near_side;
          if (!log_odds) continue;
          r.nearest_probability = node->getOccupancy();
          r.nearest_observations =
              hit_log > 0
                  ? static_cast<std::int32_t>(std::ceil(node->getLogOdds() / hit_log - 1e-6))
                  : 1;
        }
      }
  r.nearest_distance = std::max(0.0, nearest);
  const auto k = static_cast<std::size_t>(std::max(1, min_cells));
  if (near_sides.size() >= k) {
    std::nth_element(near_sides.begin(), near_sides.begin() + static_cast<std::ptrdiff_t>(k - 1),
                     near_sides.end());
    r.block_distance = near_sides[k - 1];
  }
  return r;
}

}  // namespace dfg::query_server
