// tree_from_bytes / write_bt / tree_to_bytes: a tree comes back cell for cell from its bytes; bad
// bytes (empty, truncated, garbage) throw BadTreeBytes saying what is wrong; the writer writes
// what octomap writes, without octomap's output on stderr.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dfg_map_io/octree_bytes.hpp"
#include "test_trees.hpp"

using dfg::map_io::BadTreeBytes;
using dfg::map_io::tree_from_bytes;
using dfg::map_io::tree_to_bytes;
using dfg::map_io::test::scene;
using dfg::map_io::test::tree_start;

namespace {

// The error of tree_from_bytes, "" when it read a tree.
std::string error_of(const std::vector<std::uint8_t>& bytes) {
  try {
    tree_from_bytes(bytes);
    return "";
  } catch (const BadTreeBytes& e) {
    return e.what();
  }
}

}  // namespace

TEST(OctreeBytes, AValidMapComesBackCellForCell) {
  for (double res : {0.1, 0.2}) {
    const auto t = scene(res, 500);
    const auto back = tree_from_bytes(tree_to_bytes(t));
    ASSERT_NE(back, nullptr);
    EXPECT_DOUBLE_EQ(back->getResolution(), res);
    EXPECT_EQ(back->size(), t.size());
    std::size_t leaves = 0;
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it, ++leaves) {
      const auto* n = back->search(it.getKey(), it.getDepth());
      ASSERT_NE(n, nullptr) << it.getCoordinate();
      EXPECT_EQ(back->isNodeOccupied(n), t.isNodeOccupied(*it)) << it.getCoordinate();
    }
    EXPECT_GT(leaves, 500u);
  }
}

TEST(OctreeBytes, AnEmptyTreeComesBackEmpty) {
  const auto back = tree_from_bytes(tree_to_bytes(octomap::OcTree(0.05)));
  EXPECT_EQ(back->size(), 0u);
  EXPECT_EQ(back->getRoot(), nullptr);
  EXPECT_DOUBLE_EQ(back->getResolution(), 0.05);
}

TEST(OctreeBytes, EmptyBytesAreNoTree) {
  EXPECT_THROW(tree_from_bytes({}), BadTreeBytes);
  EXPECT_EQ(error_of({}), "not a valid OctoMap binary tree: no bytes");
}

TEST(OctreeBytes, TruncatedBytesSayWhereTheyEnd) {
  const auto good = tree_to_bytes(scene(0.1, 500));
  ASSERT_EQ(error_of(good), "");
  auto cut = good;
  cut.resize(cut.size() - 5);
  EXPECT_EQ(error_of(cut), "not a valid OctoMap binary tree: data ends inside the tree");
  cut.resize(tree_start(good) - 2);
  EXPECT_EQ(error_of(cut), "not a valid OctoMap binary tree: header ends before 'data'");
}

TEST(OctreeBytes, GarbageIsRefusedBeforeOctomapReadsIt) {
  EXPECT_EQ(error_of(std::vector<std::uint8_t>(1000, 0xFF)),
            "not a valid OctoMap binary tree: not an OctoMap binary tree (first line)");
  const std::string text = "hello\nworld\n";
  EXPECT_EQ(error_of({text.begin(), text.end()}),
            "not a valid OctoMap binary tree: not an OctoMap binary tree (first line)");
  // a good header over bits that would make octomap recurse past its leaf level
  auto deep = tree_to_bytes(scene(0.1, 500));
  for (std::size_t i = tree_start(deep); i < deep.size(); ++i) deep[i] = 0xFF;
  EXPECT_EQ(error_of(deep), "not a valid OctoMap binary tree: inner node at the leaf level");
  // random bits under the header: refused or read, never a crash (ASan/UBSan builds check it)
  std::mt19937 rng(17);
  const auto good = tree_to_bytes(scene(0.1, 500));
  int refused = 0;
  for (int trial = 0; trial < 200; ++trial) {
    auto b = good;
    for (int k = 0; k < 4; ++k) {
      const std::size_t i = tree_start(b) + rng() % (b.size() - tree_start(b));
      b[i] = static_cast<std::uint8_t>(rng());
    }
    if (!error_of(b).empty()) ++refused;
  }
  EXPECT_GT(refused, 100);
}

TEST(OctreeBytes, WritesWhatOctomapWritesWithoutItsStderrOutput) {
  const auto t = scene(0.1, 500);
  std::ostringstream octomap_out(std::ios::binary);
  ASSERT_TRUE(t.writeBinaryConst(octomap_out));
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  std::ostringstream ours(std::ios::binary);
  EXPECT_TRUE(dfg::map_io::write_bt(t, ours));
  const auto bytes = tree_to_bytes(t);
  tree_from_bytes(bytes);  // reading prints nothing either
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(ours.str(), octomap_out.str());
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), octomap_out.str());
}

// The full tree (.ot, tree_to_bytes(t, true)): every node's log-odds comes back exactly; the
// bytes are what octomap's own writer gives after its header; bad ones are refused by the walk.
TEST(OctreeBytes, AFullTreeComesBackWithItsLogOdds) {
  const auto t = scene(0.1, 300);
  const auto bytes = tree_to_bytes(t, true);
  EXPECT_TRUE(dfg::map_io::has_log_odds(bytes));
  EXPECT_FALSE(dfg::map_io::has_log_odds(tree_to_bytes(t)));
  const auto back = tree_from_bytes(bytes);
  ASSERT_EQ(back->size(), t.size());
  std::size_t nodes = 0;
  for (auto it = t.begin_tree(), end = t.end_tree(); it != end; ++it, ++nodes) {
    // (search() takes depth 0 for the leaf level: the root is compared as the root)
    const auto* n = it.getDepth() == 0 ? back->getRoot() : back->search(it.getKey(), it.getDepth());
    ASSERT_NE(n, nullptr) << it.getCoordinate();
    EXPECT_EQ(n->getLogOdds(), it->getLogOdds()) << it.getCoordinate();
  }
  EXPECT_EQ(nodes, t.size());
  // octomap's writeData after the header, byte for byte
  std::ostringstream own(std::ios::binary);
  t.writeData(own);
  const std::string data = own.str();
  const std::string all(bytes.begin(), bytes.end());
  ASSERT_GT(all.size(), data.size());
  EXPECT_EQ(all.substr(all.size() - data.size()), data);
  EXPECT_EQ(tree_from_bytes(tree_to_bytes(octomap::OcTree(0.05), true))->size(), 0u);
}

TEST(OctreeBytes, ABadFullTreeIsRefusedSayingWhy) {
  const auto good = tree_to_bytes(scene(0.1, 50), true);
  const std::size_t data = std::string(good.begin(), good.end()).find("data\n") + 5;
  auto cut = good;
  cut.resize(good.size() - 3);
  EXPECT_NE(error_of(cut).find("full tree: data ends inside the tree"), std::string::npos)
      << error_of(cut);
  auto longer = good;
  longer.push_back(0);
  EXPECT_NE(error_of(longer).find("bytes left after the tree"), std::string::npos);
  auto nan = good;
  const float bad = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + data, &bad, sizeof bad);  // the root's log-odds
  EXPECT_NE(error_of(nan).find("not finite"), std::string::npos) << error_of(nan);
  // a chain of single children 17 levels deep: below the leaf level
  std::string deep = "# Octomap OcTree file\nid OcTree\nsize 18\nres 0.1\ndata\n";
  for (int d = 0; d < 18; ++d) {
    const float v = 0.5f;
    deep.append(reinterpret_cast<const char*>(&v), sizeof v);
    deep.push_back(d < 17 ? '\x01' : '\x00');
  }
  EXPECT_NE(error_of(std::vector<std::uint8_t>(deep.begin(), deep.end())).find("leaf level"),
            std::string::npos);
}
