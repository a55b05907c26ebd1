#pragma once
// The occupancy map as bytes: the `data` of dfg.msg.OccupancyMap is an OctoMap binary tree (.bt:
// a text header, then 2 bits per child, maximum-likelihood occupancy only). The map node writes
// it, the query server and the map quality evaluation read it; this is the one implementation of
// both directions.
#include <octomap/OcTree.h>

#include <cstdint>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <vector>

namespace dfg::map_io {

/// Bytes that are not a valid OctoMap binary tree; what() says what is wrong with them.
class BadTreeBytes : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a tree from .bt bytes after check_bt_bytes() has walked every one of them, so that
/// octomap never sees bad input. Throws BadTreeBytes for empty, truncated, malformed or
/// over-long bytes. Prints nothing (octomap's readBinary() writes a line to stdout per tree).
std::unique_ptr<octomap::OcTree> tree_from_bytes(const std::vector<std::uint8_t>& bytes);

/// Writes the .bt form of `tree` byte for byte as octomap's writeBinaryConst() does, which is
/// not used because Debian's liboctomap is built with its debug output on and prints " done." to
/// stderr for every tree written. Returns out.good().
bool write_bt(const octomap::OcTree& tree, std::ostream& out);

/// The bytes write_bt() writes.
std::vector<std::uint8_t> tree_to_bytes(const octomap::OcTree& tree);

}  // namespace dfg::map_io
