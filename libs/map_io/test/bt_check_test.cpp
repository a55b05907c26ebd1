// check_bt_bytes on trees written by octomap itself, and on every kind of broken bytes: each is
// refused with the reason, never read past its end.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <sstream>
#include <string>
#include <vector>

#include "dfg_map_io/bt_check.hpp"
#include "test_trees.hpp"

using dfg::map_io::check_bt_bytes;
using dfg::map_io::test::scene;
using dfg::map_io::test::tree_start;

namespace {

// octomap's own writer (it prints " done." to stderr; fine in a test)
std::vector<std::uint8_t> octomap_bytes(const octomap::OcTree& t) {
  std::ostringstream s(std::ios::binary);
  t.writeBinaryConst(s);
  const std::string b = s.str();
  return {b.begin(), b.end()};
}

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

TEST(BtCheck, AcceptsTreesWrittenByOctomap) {
  for (double res : {0.1, 0.25}) {
    const auto t = scene(res);
    const auto bytes = octomap_bytes(t);
    const auto c = check_bt_bytes(bytes);
    ASSERT_TRUE(c.ok) << c.error;
    EXPECT_TRUE(c.error.empty());
    EXPECT_EQ(c.nodes, t.size());
    EXPECT_DOUBLE_EQ(c.resolution, res);
    EXPECT_EQ(c.data_offset, tree_start(bytes));
  }
}

TEST(BtCheck, AcceptsAnEmptyTree) {
  const auto c = check_bt_bytes(octomap_bytes(octomap::OcTree(0.1)));
  ASSERT_TRUE(c.ok) << c.error;
  EXPECT_EQ(c.nodes, 0u);
}

TEST(BtCheck, RefusesNoBytes) {
  const auto c = check_bt_bytes({});
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.error, "no bytes");
}

TEST(BtCheck, RefusesBytesThatAreNoOctomapFile) {
  EXPECT_EQ(check_bt_bytes(std::vector<std::uint8_t>(1000, 0xFF)).error,
            "not an OctoMap binary tree (first line)");
  EXPECT_EQ(check_bt_bytes(bytes_of("# Octomap OcTree text file\n")).error,
            "not an OctoMap binary tree (first line)");
  EXPECT_EQ(check_bt_bytes(bytes_of("no newline at all")).error,
            "not an OctoMap binary tree (first line)");
}

TEST(BtCheck, RefusesBrokenHeaders) {
  const std::string first = "# Octomap OcTree binary file\n";
  EXPECT_EQ(check_bt_bytes(bytes_of(first + "id OcTree\nsize 1\n")).error,
            "header ends before 'data'");
  EXPECT_EQ(check_bt_bytes(bytes_of(first + "id ColorOcTree\nsize 1\nres 0.1\ndata\n")).error,
            "tree type 'ColorOcTree', expected OcTree");
  EXPECT_EQ(check_bt_bytes(bytes_of(first + "id OcTree\nsize 1\nres 0\ndata\n")).error,
            "bad resolution or size in the header");
  EXPECT_EQ(check_bt_bytes(bytes_of(first + "id OcTree\nsize -2\nres 0.1\ndata\n")).error,
            "bad resolution or size in the header");
  EXPECT_EQ(check_bt_bytes(bytes_of(first + "id OcTree\nsize 1\nres nan\ndata\n")).error,
            "bad resolution or size in the header");
  EXPECT_EQ(check_bt_bytes(bytes_of(first + "id OcTree\ncolour red\n")).error,
            "unknown header line 'colour red'");
}

TEST(BtCheck, RefusesTruncatedTrees) {
  const auto good = octomap_bytes(scene(0.1));
  for (std::size_t cut : {std::size_t{1}, std::size_t{3}, good.size() - tree_start(good)}) {
    auto b = good;
    b.resize(b.size() - cut);
    const auto c = check_bt_bytes(b);
    EXPECT_FALSE(c.ok) << "cut " << cut;
    EXPECT_EQ(c.error, "data ends inside the tree") << "cut " << cut;
  }
  auto header_only = good;
  header_only.resize(tree_start(good) - 3);  // inside the "data" line
  EXPECT_EQ(check_bt_bytes(header_only).error, "header ends before 'data'");
}

TEST(BtCheck, RefusesGarbageTreeBits) {
  const auto good = octomap_bytes(scene(0.1));
  // every byte after the header says "inner node": a subtree deeper than the 16 levels
  auto deep = good;
  for (std::size_t i = tree_start(good); i < deep.size(); ++i) deep[i] = 0xFF;
  EXPECT_EQ(check_bt_bytes(deep).error, "inner node at the leaf level");
  // leaves only where the header promised more nodes
  auto flat = good;
  for (std::size_t i = tree_start(good); i < flat.size(); ++i) flat[i] = 0x55;
  EXPECT_FALSE(check_bt_bytes(flat).ok);
  auto extra = good;
  extra.push_back(0);
  EXPECT_EQ(check_bt_bytes(extra).error, "bytes left after the tree");
}

TEST(BtCheck, RefusesANodeCountOtherThanTheHeaders) {
  const auto t = scene(0.1);
  auto text = [&](long long size) {
    auto b = octomap_bytes(t);
    std::string s(b.begin(), b.end());
    const auto at = s.find("\nsize ") + 6;
    s.replace(at, s.find('\n', at) - at, std::to_string(size));
    return bytes_of(s);
  };
  EXPECT_TRUE(check_bt_bytes(text(static_cast<long long>(t.size()))).ok);
  EXPECT_EQ(check_bt_bytes(text(static_cast<long long>(t.size()) + 1)).error,
            "node count differs from the header's size");
  EXPECT_EQ(check_bt_bytes(text(static_cast<long long>(t.size()) - 1)).error,
            "more nodes than the header's size");
}
