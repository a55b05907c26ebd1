#pragma once
// Trees and byte offsets shared by the map_io tests.
#include <octomap/OcTree.h>

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace dfg::map_io::test {

/// Free space up to an occupied wall 2 m ahead, and `scattered` occupied cells at random within
/// +-3 m; pruned, so that some inner nodes stand for whole blocks.
inline octomap::OcTree scene(double res, int scattered = 0) {
  octomap::OcTree t(res);
  for (double x = -1; x < 1; x += res)
    for (double y = -1; y < 1; y += res)
      for (double z = 0; z < 2.1; z += res) t.updateNode(x, y, z, z >= 2.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < scattered; ++i) t.updateNode(u(rng), u(rng), u(rng), true);
  t.updateInnerOccupancy();
  t.prune();
  return t;
}

/// Where the tree bits start: after the header's "data" line.
inline std::size_t tree_start(const std::vector<std::uint8_t>& b) {
  return std::string(b.begin(), b.end()).find("\ndata\n") + 6;
}

}  // namespace dfg::map_io::test
