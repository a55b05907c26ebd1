#pragma once
// Checks the bytes of an OctoMap binary tree (.bt) before octomap reads them: octomap's reader
// trusts its input (it recurses past the leaf level on a bad bit pattern and reads past the end),
// so a corrupt map message must be refused first.
#include <cstdint>
#include <string>
#include <vector>

namespace dfg::query {

struct BtCheck {
  bool ok = false;
  std::string error;       ///< what is wrong, when !ok
  double resolution = 0;
  std::uint64_t nodes = 0;  ///< as counted in the data (equal to the header's size when ok)
};

/// Parses the header ("# Octomap OcTree binary file", id OcTree, size, res, data) and walks the
/// tree bits: every inner node above the leaf level (depth < 16), the node count equal to the
/// header's, and the data ending exactly with the last node.
BtCheck check_bt_bytes(const std::vector<std::uint8_t>& bytes);

}  // namespace dfg::query
