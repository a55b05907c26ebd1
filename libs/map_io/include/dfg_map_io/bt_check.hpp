#pragma once
// Checks the bytes of an OctoMap binary tree (a .bt file) before octomap reads them: octomap's
// reader trusts its input (on a bad bit pattern it recurses past the leaf level, and it reads past
// the end of truncated data), so bytes from a message or a file must be walked here first.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dfg::map_io {

/// What check_bt_bytes() found.
struct BtCheck {
  bool ok = false;
  std::string error;  ///< what is wrong, when !ok
  double resolution = 0;
  std::uint64_t nodes = 0;      ///< as counted in the data (equal to the header's size when ok)
  std::size_t data_offset = 0;  ///< where the tree bits start (after the header's "data" line)
};

/// Parses the header ("# Octomap OcTree binary file", id OcTree, size, res, data) and walks the
/// tree bits: every inner node above the leaf level (depth < 16), the node count equal to the
/// header's, and the data ending exactly with the last node.
BtCheck check_bt_bytes(const std::vector<std::uint8_t>& bytes);

}  // namespace dfg::map_io
