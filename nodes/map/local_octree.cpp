#include "local_octree.hpp"

#include <algorithm>
#include <cmath>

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
                                   const unsigned kmin[3], const unsigned kmax[3],
                                   bool& now_empty) {
  now_empty = false;
  std::size_t removed = 0;
  if (!nodeHasChildren(node)) {
    // a pruned node straddling the border: split it (its children copy its value); a leaf at
    // full depth is never partly outside, its parent decided on it
    if (depth >= tree_depth) return 0;
    if (node->*kChildren) {  // an empty child array left behind by octomap: free it first
      delete[](node->*kChildren);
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
  for (const auto& o : origins) insert_from(points, o, max_range, method);
  finish_insert(method);
}

void LocalOcTree::insert_bundles(const std::vector<RayBundle>& bundles, double max_range,
                                 InsertMethod method) {
  for (const auto& b : bundles) insert_from(b.points, b.origin, max_range, method);
  finish_insert(method);
}

void LocalOcTree::insert_from(const octomap::Pointcloud& points, const octomap::point3d& origin,
                              double max_range, InsertMethod method) {
  switch (method) {
    case InsertMethod::kInsertPointCloud:
      insertPointCloud(points, origin, max_range, /*lazy_eval=*/false);
      return;
    case InsertMethod::kGrid:
      insert_grid(points, origin, max_range);
      return;
    case InsertMethod::kBatch: {
      octomap::KeySet free_cells, occupied_cells;
      computeUpdate(points, origin, free_cells, occupied_cells, max_range);
      for (const auto& k : free_cells) updateNode(k, false, /*lazy_eval=*/true);
      for (const auto& k : occupied_cells) updateNode(k, true, /*lazy_eval=*/true);
      return;
    }
  }
}

void LocalOcTree::finish_insert(InsertMethod method) {
  if (method != InsertMethod::kInsertPointCloud) updateInnerOccupancy();
}

// One descent from the root to the leaf of `key`, creating nodes on the way and splitting pruned
// ones, as octomap's updateNodeRecurs does with lazy_eval (inner nodes are left for
// updateInnerOccupancy); octomap's updateNode also searches the leaf first, to skip updates that
// clamping makes no-ops, which costs a second descent.
void LocalOcTree::update_leaf_lazy(const octomap::OcTreeKey& key, float log_odds_update) {
  bool just_created = false;
  if (!root) {
    root = new octomap::OcTreeNode();
    ++tree_size;
    just_created = true;
  }
  octomap::OcTreeNode* node = root;
  for (unsigned depth = 0; depth < tree_depth; ++depth) {
    const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - depth));
    bool created = false;
    if (!nodeChildExists(node, pos)) {
      if (!nodeHasChildren(node) && !just_created) {
        expandNode(node);  // a pruned node: its children take its value
      } else {
        createNodeChild(node, pos);
        created = true;
      }
    }
    node = getNodeChild(node, pos);
    just_created = created;
  }
  updateNodeLogOdds(node, log_odds_update);
}

// computeUpdate for one origin with the same rays and keys (octomap's computeRayKeys, the same
// max-range rule), deduplicated in a dense grid over the cube the rays can reach; then the
// updates: free cells once, end points once, an end point wins over a free pass.
void LocalOcTree::insert_grid(const octomap::Pointcloud& points, const octomap::point3d& origin,
                              double max_range) {
  octomap::OcTreeKey ko;
  if (!coordToKeyChecked(origin, ko)) return;
  const int reach = static_cast<int>(std::ceil(max_range / resolution)) + 2;
  int lo[3], dim[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(ko[a]) - reach;
    dim[a] = 2 * reach + 1;
  }
  const std::size_t cells = static_cast<std::size_t>(dim[0]) * dim[1] * dim[2];
  if (cells > (std::size_t{1} << 27)) {  // an absurd max_range: fall back to hash sets
    octomap::KeySet free_cells, occupied_cells;
    computeUpdate(points, origin, free_cells, occupied_cells, max_range);
    for (const auto& k : free_cells) update_leaf_lazy(k, prob_miss_log);
    for (const auto& k : occupied_cells) update_leaf_lazy(k, prob_hit_log);
    return;
  }
  if (marks_.size() < cells) marks_.assign(cells, 0);
  auto index = [&](const octomap::OcTreeKey& k) {
    return (static_cast<std::size_t>(static_cast<int>(k[2]) - lo[2]) * dim[1] +
            static_cast<std::size_t>(static_cast<int>(k[1]) - lo[1])) *
               dim[0] +
           static_cast<std::size_t>(static_cast<int>(k[0]) - lo[0]);
  };
  constexpr std::uint8_t kFree = 1, kOccupied = 2;
  free_keys_.clear();
  occupied_keys_.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const octomap::point3d& p = points[i];
    if (max_range < 0.0 || (p - origin).norm() <= max_range) {
      if (computeRayKeys(origin, p, ray_)) {
        for (const auto& k : ray_) {
          std::uint8_t& m = marks_[index(k)];
          if (m == 0) {
            m = kFree;
            free_keys_.push_back(k);
          }
        }
      }
      octomap::OcTreeKey k;
      if (coordToKeyChecked(p, k)) {
        std::uint8_t& m = marks_[index(k)];
        if (m != kOccupied) {
          if (m == 0) free_keys_.push_back(k);  // listed once, so that its mark is cleared
          m = kOccupied;
          occupied_keys_.push_back(k);
        }
      }
    } else {
      const octomap::point3d direction = (p - origin).normalized();
      const octomap::point3d end = origin + direction * static_cast<float>(max_range);
      if (computeRayKeys(origin, end, ray_)) {
        for (const auto& k : ray_) {
          std::uint8_t& m = marks_[index(k)];
          if (m == 0) {
            m = kFree;
            free_keys_.push_back(k);
          }
        }
      }
    }
  }
  for (const auto& k : free_keys_) {
    std::uint8_t& m = marks_[index(k)];
    if (m == kFree) update_leaf_lazy(k, prob_miss_log);
    m = 0;
  }
  for (const auto& k : occupied_keys_) update_leaf_lazy(k, prob_hit_log);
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

}  // namespace dfg::map
