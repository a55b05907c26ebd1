#include "local_octree.hpp"

#include <algorithm>
#include <sstream>

namespace dfg::map {
namespace {

// octomap keeps a node's child array private to OcTreeBaseImpl (a friend). A pointer to the
// protected member, formed through a derived class as the language allows, lets the crop free an
// emptied child array, which nothing public does.
using ChildArray = octomap::AbstractOcTreeNode** octomap::OcTreeDataNode<float>::*;
struct ChildAccess : octomap::OcTreeNode {
  static ChildArray member() { return &ChildAccess::children; }
};
const ChildArray kChildren = ChildAccess::member();

}  // namespace

std::size_t LocalOcTree::destroy(octomap::OcTreeNode* node) {
  std::size_t n = 1;
  auto& children = node->*kChildren;
  if (children) {
    for (unsigned i = 0; i < 8; ++i)
      if (children[i]) n += destroy(static_cast<octomap::OcTreeNode*>(children[i]));
    delete[] children;
    children = nullptr;
  }
  delete node;
  return n;
}

std::size_t LocalOcTree::crop_node(octomap::OcTreeNode* node, unsigned depth, const unsigned lo[3],
                                   const unsigned kmin[3], const unsigned kmax[3], bool& now_empty) {
  now_empty = false;
  std::size_t removed = 0;
  if (!nodeHasChildren(node)) {
    // a pruned node straddling the border: split it (its children copy its value); a leaf at
    // full depth is never partly outside, its parent decided on it
    if (depth >= tree_depth) return 0;
    if (node->*kChildren) {  // an empty child array left behind by octomap: free it first
      delete[] (node->*kChildren);
      node->*kChildren = nullptr;
    }
    expandNode(node);
  }
  const unsigned half = 1u << (tree_depth - depth - 1);  // child edge in keys
  auto& children = node->*kChildren;
  bool any = false;
  for (unsigned i = 0; i < 8; ++i) {
    if (!children[i]) continue;
    unsigned clo[3];
    bool outside = false, inside = true;
    for (int a = 0; a < 3; ++a) {
      clo[a] = lo[a] + (((i >> a) & 1u) ? half : 0u);
      const unsigned chi = clo[a] + half - 1;
      outside = outside || chi < kmin[a] || clo[a] > kmax[a];
      inside = inside && clo[a] >= kmin[a] && chi <= kmax[a];
    }
    auto* child = static_cast<octomap::OcTreeNode*>(children[i]);
    if (!outside && !inside) {
      bool child_empty = false;
      removed += crop_node(child, depth + 1, clo, kmin, kmax, child_empty);
      outside = child_empty;
    }
    if (outside) {
      removed += destroy(child);
      children[i] = nullptr;
    } else {
      any = true;
    }
  }
  if (!any) {
    delete[] children;
    children = nullptr;
    now_empty = true;
  } else {
    node->updateOccupancyChildren();
  }
  return removed;
}

std::size_t LocalOcTree::crop(const octomap::point3d& lo, const octomap::point3d& hi) {
  if (!root) return 0;
  unsigned kmin[3], kmax[3];
  const unsigned top = 2 * tree_max_val - 1;
  for (int a = 0; a < 3; ++a) {
    // keys of the cells whose centres lie in [lo, hi], clamped to the tree's extent
    const double kl = std::ceil(lo(a) / resolution - 0.5) + tree_max_val;
    const double kh = std::floor(hi(a) / resolution - 0.5) + tree_max_val;
    if (kh < 0 || kl > top || kl > kh) {  // nothing inside the box
      const std::size_t n = tree_size;
      clear();
      return n;
    }
    kmin[a] = static_cast<unsigned>(std::max(0.0, kl));
    kmax[a] = static_cast<unsigned>(std::min<double>(top, kh));
  }
  const unsigned zero[3] = {0, 0, 0};
  bool empty = false;
  std::size_t removed = crop_node(root, 0, zero, kmin, kmax, empty);
  if (empty) {
    removed += destroy(root);
    root = nullptr;
  }
  tree_size -= removed;
  size_changed = true;
  return removed;
}

void LocalOcTree::insert_cloud(const octomap::Pointcloud& points,
                               const std::vector<octomap::point3d>& origins, double max_range,
                               InsertMethod method) {
  if (method == InsertMethod::kInsertPointCloud) {
    for (const auto& o : origins) insertPointCloud(points, o, max_range, /*lazy_eval=*/false);
    return;
  }
  octomap::KeySet free_cells, occupied_cells;
  for (const auto& o : origins) {
    free_cells.clear();
    occupied_cells.clear();
    computeUpdate(points, o, free_cells, occupied_cells, max_range);
    for (const auto& k : free_cells) updateNode(k, false, /*lazy_eval=*/true);
    for (const auto& k : occupied_cells) updateNode(k, true, /*lazy_eval=*/true);
  }
  updateInnerOccupancy();
}

void LocalOcTree::count_node(const octomap::OcTreeNode* node, unsigned depth, CellCounts& c) const {
  if (!nodeHasChildren(node)) {
    const std::int64_t cells = std::int64_t{1} << (3 * (tree_depth - depth));
    (isNodeOccupied(node) ? c.occupied : c.free) += cells;
    return;
  }
  for (unsigned i = 0; i < 8; ++i)
    if (nodeChildExists(node, i)) count_node(getNodeChild(node, i), depth + 1, c);
}

CellCounts LocalOcTree::count_cells() const {
  CellCounts c;
  if (root) count_node(root, 0, c);
  return c;
}

std::vector<std::uint8_t> LocalOcTree::to_binary() const {
  std::ostringstream s(std::ios::binary);
  writeBinaryConst(s);
  const std::string bytes = s.str();
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

}  // namespace dfg::map
