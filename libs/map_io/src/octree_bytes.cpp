#include "dfg_map_io/octree_bytes.hpp"

#include <algorithm>
#include <sstream>
#include <string>

#include "dfg_map_io/bt_check.hpp"

namespace dfg::map_io {

std::unique_ptr<octomap::OcTree> tree_from_bytes(const std::vector<std::uint8_t>& bytes) {
  const BtCheck check = check_tree_bytes(bytes);
  if (!check.ok)
    throw BadTreeBytes(std::string("not a valid OctoMap ") +
                       (check.log_odds ? "full tree: " : "binary tree: ") + check.error);
  auto tree = std::make_unique<octomap::OcTree>(check.resolution);
  // An empty tree has no node bytes at all, and readBinaryData() would read a root from them.
  if (check.nodes == 0) return tree;
  // The header is read above; readBinaryData() reads the tree bits only (readBinary() would
  // parse the header again and print "Reading binary octree type ..." to stdout).
  std::istringstream s(
      std::string(bytes.begin() + static_cast<std::ptrdiff_t>(check.data_offset), bytes.end()),
      std::ios::binary);
  if (check.log_odds) {
    tree->readData(s);
    if (!s || tree->size() != check.nodes)
      throw BadTreeBytes("OctoMap could not read the nodes of a checked full tree");
    return tree;
  }
  if (!tree->readBinaryData(s) || tree->size() != check.nodes)
    throw BadTreeBytes("OctoMap could not read the tree bits of a checked binary tree");
  return tree;
}

namespace {
// The header octomap 1.9 writes before either form, line for line, after the form's first line
// (AbstractOccupancyOcTree::binaryFileHeader for .bt, AbstractOcTree::fileHeader for .ot).
void write_header(const octomap::OcTree& tree, const char* first_line, std::ostream& out) {
  out << first_line << "\n"
      << "# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
      << "id " << tree.getTreeType() << "\n"
      << "size " << tree.size() << "\n"
      << "res " << tree.getResolution() << "\n"
      << "data\n";
}
}  // namespace

bool write_bt(const octomap::OcTree& tree, std::ostream& out) {
  write_header(tree, "# Octomap OcTree binary file", out);  // as writeBinaryConst
  tree.writeBinaryData(out);
  return out.good();
}

bool write_ot(const octomap::OcTree& tree, std::ostream& out) {
  write_header(tree, "# Octomap OcTree file", out);  // as AbstractOcTree::write
  tree.writeData(out);
  return out.good();
}

std::vector<std::uint8_t> tree_to_bytes(const octomap::OcTree& tree, bool log_odds) {
  std::ostringstream s(std::ios::binary);
  if (log_odds)
    write_ot(tree, s);
  else
    write_bt(tree, s);
  const std::string bytes = s.str();
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

bool has_log_odds(const std::vector<std::uint8_t>& bytes) {
  static const std::string kFirst = "# Octomap OcTree file\n";
  return bytes.size() >= kFirst.size() && std::equal(kFirst.begin(), kFirst.end(), bytes.begin());
}

}  // namespace dfg::map_io
