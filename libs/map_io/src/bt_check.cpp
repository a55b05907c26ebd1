#include "dfg_map_io/bt_check.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace dfg::map_io {

namespace {

// The header both kinds share after their first line: id OcTree, size, res, then "data".
// Returns the offset of the data, or 0 with c.error set.
std::size_t parse_header(std::string_view all, std::string_view first, const char* kind, BtCheck& c,
                         long long& size) {
  std::size_t pos = 0;
  auto next_line = [&](std::string_view& line) {
    const std::size_t nl = all.find('\n', pos);
    if (nl == std::string_view::npos) return false;
    line = all.substr(pos, nl - pos);
    pos = nl + 1;
    return true;
  };
  std::string_view line;
  if (!next_line(line) || line.substr(0, first.size()) != first) {
    c.error = std::string("not an OctoMap ") + kind + " (first line)";
    return 0;
  }
  std::string id;
  size = -1;
  double res = 0;
  for (;;) {
    if (!next_line(line)) {
      c.error = "header ends before 'data'";
      return 0;
    }
    if (line.empty() || line[0] == '#') continue;
    if (line == "data") break;
    const std::string text(line);
    if (text.rfind("id ", 0) == 0)
      id = text.substr(3);
    else if (text.rfind("size ", 0) == 0)
      size = std::strtoll(text.c_str() + 5, nullptr, 10);
    else if (text.rfind("res ", 0) == 0)
      res = std::strtod(text.c_str() + 4, nullptr);
    else {
      c.error = "unknown header line '" + text + "'";
      return 0;
    }
  }
  if (id != "OcTree") {
    c.error = "tree type '" + id + "', expected OcTree";
    return 0;
  }
  if (!(std::isfinite(res) && res > 0) || size < 0) {
    c.error = "bad resolution or size in the header";
    return 0;
  }
  c.resolution = res;
  c.data_offset = pos;
  return pos;
}

constexpr std::string_view kBtFirstLine = "# Octomap OcTree binary file";
constexpr std::string_view kOtFirstLine = "# Octomap OcTree file";

// The checks after a walk: the data ended with the last node, which was the header's last.
BtCheck finish(BtCheck c, bool at_end, std::uint64_t nodes, long long size) {
  if (!at_end) {
    c.error = "bytes left after the tree";
    return c;
  }
  if (nodes != static_cast<std::uint64_t>(size)) {
    c.error = "node count differs from the header's size";
    return c;
  }
  c.nodes = nodes;
  c.ok = true;
  return c;
}

}  // namespace

BtCheck check_bt_bytes(const std::vector<std::uint8_t>& bytes) {
  BtCheck c;
  if (bytes.empty()) {
    c.error = "no bytes";
    return c;
  }
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  long long size = -1;
  std::size_t pos = parse_header(all, kBtFirstLine, "binary tree", c, size);
  if (pos == 0) return c;
  // Pre-order walk: a node is 2 bytes, 2 bits per child (00 unknown, 01 occupied leaf, 10 free
  // leaf, 11 inner node whose own bytes follow, depth first).
  constexpr unsigned kLeafDepth = 16;
  std::uint64_t nodes = 0;
  if (size > 0) {
    nodes = 1;  // the root
    struct Frame {
      unsigned depth;
      unsigned char inner_children;  // still to read
    };
    std::vector<Frame> stack{{0, 1}};  // a virtual parent of the root
    while (!stack.empty()) {
      if (stack.back().inner_children == 0) {
        stack.pop_back();
        continue;
      }
      --stack.back().inner_children;
      const unsigned depth = stack.back().depth;  // of the node whose bytes come now
      if (pos + 2 > all.size()) {
        c.error = "data ends inside the tree";
        return c;
      }
      const auto b0 = static_cast<unsigned char>(all[pos]),
                 b1 = static_cast<unsigned char>(all[pos + 1]);
      pos += 2;
      unsigned char inner = 0;
      for (int i = 0; i < 8; ++i) {
        const unsigned code = ((i < 4 ? b0 : b1) >> (2 * (i % 4))) & 3u;
        if (code == 0) continue;
        ++nodes;
        if (code == 3) {
          if (depth + 1 >= kLeafDepth) {
            c.error = "inner node at the leaf level";
            return c;
          }
          ++inner;
        }
      }
      if (nodes > static_cast<std::uint64_t>(size)) {
        c.error = "more nodes than the header's size";
        return c;
      }
      if (inner > 0) stack.push_back({depth + 1, inner});
    }
  }
  return finish(c, pos == all.size(), nodes, size);
}

}  // namespace dfg::map_io

namespace dfg::map_io {

BtCheck check_ot_bytes(const std::vector<std::uint8_t>& bytes) {
  BtCheck c;
  c.log_odds = true;
  if (bytes.empty()) {
    c.error = "no bytes";
    return c;
  }
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  long long size = -1;
  std::size_t pos = parse_header(all, kOtFirstLine, "full tree", c, size);
  if (pos == 0) return c;
  // Pre-order walk: a node is its log-odds (float) and a byte whose bit i says child i follows.
  constexpr unsigned kLeafDepth = 16;
  std::uint64_t nodes = 0;
  if (size > 0) {
    struct Frame {
      unsigned depth;
      unsigned char children;  // still to read
    };
    std::vector<Frame> stack{{0, 1}};  // a virtual parent of the root
    while (!stack.empty()) {
      if (stack.back().children == 0) {
        stack.pop_back();
        continue;
      }
      --stack.back().children;
      const unsigned depth = stack.back().depth;
      if (pos + 5 > all.size()) {
        c.error = "data ends inside the tree";
        return c;
      }
      float value;
      std::memcpy(&value, all.data() + pos, sizeof value);
      const auto flags = static_cast<unsigned char>(all[pos + 4]);
      pos += 5;
      if (!std::isfinite(value)) {
        c.error = "a node's log-odds is not finite";
        return c;
      }
      if (++nodes > static_cast<std::uint64_t>(size)) {
        c.error = "more nodes than the header's size";
        return c;
      }
      unsigned char children = 0;
      for (int i = 0; i < 8; ++i) children += (flags >> i) & 1u;
      if (children > 0) {
        if (depth + 1 > kLeafDepth) {
          c.error = "children below the leaf level";
          return c;
        }
        stack.push_back({depth + 1, children});
      }
    }
  }
  return finish(c, pos == all.size(), nodes, size);
}

BtCheck check_tree_bytes(const std::vector<std::uint8_t>& bytes) {
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (all.substr(0, kOtFirstLine.size() + 1) == std::string(kOtFirstLine) + "\n")
    return check_ot_bytes(bytes);
  return check_bt_bytes(bytes);
}

}  // namespace dfg::map_io
