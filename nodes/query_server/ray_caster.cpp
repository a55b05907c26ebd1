#include "ray_caster.hpp"

#include <cmath>
#include <limits>

namespace dfg::query_server {

RayResult cast_ray(const octomap::OcTree& tree, const Vec& origin, const Vec& direction,
                   double limit, double unknown_from) {
  RayResult r;
  octomap::OcTreeKey key;
  if (!tree.coordToKeyChecked(origin[0], origin[1], origin[2], key)) {
    r.unknown = true;
    return r;
  }
  const double res = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    if (direction[a] > 0)
      step[a] = 1;
    else if (direction[a] < 0)
      step[a] = -1;
    else
      step[a] = 0;
    if (step[a] != 0) {
      const double border = tree.keyToCoord(key[a]) + step[a] * res * 0.5;
      t_max[a] = (border - origin[a]) / direction[a];
      t_delta[a] = res / std::abs(direction[a]);
    } else {
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  const unsigned top = 2u * 32768u - 1u;
  double entry = 0;  // where the ray entered the current cell
  for (;;) {
    const octomap::OcTreeNode* node = tree.search(key);
    const int a =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (node) {
      if (tree.isNodeOccupied(node)) {
        r.hit = true;
        r.hit_distance = entry;
        return r;
      }
    } else if (!r.unknown && t_max[a] > unknown_from) {  // t_max[a]: where the ray leaves it
      r.unknown = true;
      r.unknown_distance = entry;
    }
    entry = t_max[a];
    if (!(entry < limit)) return r;
    if ((step[a] < 0 && key[a] == 0) || (step[a] > 0 && key[a] == top)) {  // leaves the tree
      if (!r.unknown) {
        r.unknown = true;
        r.unknown_distance = entry;
      }
      return r;
    }
    key[a] = static_cast<octomap::key_type>(static_cast<int>(key[a]) + step[a]);
    t_max[a] += t_delta[a];
  }
}

}  // namespace dfg::query_server
