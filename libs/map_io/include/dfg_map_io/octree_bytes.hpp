#pragma once
// The occupancy map as bytes: the `data` of dfg.msg.OccupancyMap is an OctoMap binary tree (.bt:
// a text header, then 2 bits per child, maximum-likelihood occupancy only) or, when the map node
// is asked for it (`encoding: ot`), a full tree (.ot: every node's log-odds, 5 bytes a node), from
// which the query server tells how sure the map is of a cell. The map node writes them, the query
// server, the view and the map quality evaluation read them; this is the one implementation of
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

/// Reads a tree from .bt or .ot bytes after check_tree_bytes() has walked every one of them, so
/// that octomap never sees bad input. Throws BadTreeBytes for empty, truncated, malformed or
/// over-long bytes. Prints nothing (octomap's readBinary() writes a line to stdout per tree).
std::unique_ptr<octomap::OcTree> tree_from_bytes(const std::vector<std::uint8_t>& bytes);

/// Writes the .bt form of `tree` byte for byte as octomap's writeBinaryConst() does, which is
/// not used because Debian's liboctomap is built with its debug output on and prints " done." to
/// stderr for every tree written. Returns out.good().
bool write_bt(const octomap::OcTree& tree, std::ostream& out);

/// The .ot form (header as octomap's AbstractOcTree::write, then OcTree::writeData).
bool write_ot(const octomap::OcTree& tree, std::ostream& out);

/// The bytes write_bt() writes, or with `log_odds` those of write_ot().
std::vector<std::uint8_t> tree_to_bytes(const octomap::OcTree& tree, bool log_odds = false);

/// Whether bytes are a full tree (.ot, with log-odds) by their first line; checks nothing else.
bool has_log_odds(const std::vector<std::uint8_t>& bytes);

}  // namespace dfg::map_io
