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
  bool log_odds = false;        ///< a full tree (.ot: every node's log-odds), not a .bt
};

/// Parses the header ("# Octomap OcTree binary file", id OcTree, size, res, data) and walks the
/// tree bits: every inner node above the leaf level (depth < 16), the node count equal to the
/// header's, and the data ending exactly with the last node.
BtCheck check_bt_bytes(const std::vector<std::uint8_t>& bytes);

/// The same for a full tree (a .ot file: "# Octomap OcTree file", the same header lines, then per
/// node in pre-order its log-odds as a 4-byte float, finite, and one byte of child flags).
BtCheck check_ot_bytes(const std::vector<std::uint8_t>& bytes);

/// check_bt_bytes() or check_ot_bytes(), by the first line.
BtCheck check_tree_bytes(const std::vector<std::uint8_t>& bytes);

}  // namespace dfg::map_io
