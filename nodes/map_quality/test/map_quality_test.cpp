// map_quality against hand-made truths and maps: a wall 3 m ahead seen by a true depth image;
// a map holding that wall scores full recall and no truly free cells, a map holding cells in
// the free space before it scores every cell as truly free, a map of cells the truth never saw
// counts them as unobserved; a bad map is not scored.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>
#include <string>

#include "dfg/testing.hpp"
#include "dfg_map_io/octree_bytes.hpp"
#include "map_quality.hpp"

using dfg::map_quality::MapQuality;
using dfg::map_quality::Score;

namespace {

dfg::msg::Image wall_depth(float z) {
  dfg::msg::Image d;
  d.width = d.camera.width = 64;
  d.height = d.camera.height = 48;
  d.camera.fx = d.camera.fy = 50;
  d.camera.cx = 32;
  d.camera.cy = 24;
  d.encoding = dfg::msg::Image::Encoding::kDepth32F;
  d.step = d.width * 4;
  d.data.resize(static_cast<std::size_t>(d.step) * d.height);
  const auto cells = static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height);
  for (std::size_t i = 0; i < cells; ++i) std::memcpy(d.data.data() + 4 * i, &z, 4);
  return d;
}

dfg::msg::Pose identity() {
  dfg::msg::Pose p;
  p.T.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  p.T.t = {0, 0, 0};  // Vec3
  return p;
}

/// A map whose occupied cells are the wall's points at depth z (same rays as the depth image).
dfg::msg::OccupancyMap map_at(float z, double res = 0.1) {
  octomap::OcTree t(res);
  for (float x = -1.5f; x <= 1.5f; x += 0.05f)
    for (float y = -1.0f; y <= 1.0f; y += 0.05f) t.updateNode(octomap::point3d(x, y, z), true);
  dfg::msg::OccupancyMap m;
  m.resolution = res;
  m.data = dfg::map_io::tree_to_bytes(t);
  m.voi_center = {0, 0, 2.5};
  m.voi_size = {5, 5, 5};
  return m;
}

/// The wall's true depth image and its true pose (the identity) through the graph inputs, at
/// `stamp`; returns the pose.
dfg::msg::Pose feed_wall(dfg::testing::NodeRunner& r, dfg::Nanos stamp) {
  auto d = wall_depth(3.0f);
  auto p = identity();
  d.stamp = p.stamp = stamp;
  r.push("depth", d);
  r.push("truth", p);
  r.step();
  return p;
}

}  // namespace

TEST(MapQuality, TheTrueWallIsRecalledAndCellsBeforeItAreTrulyFree) {
  auto r = dfg::testing::NodeRunner::of<MapQuality>({{"stride", 1}});
  auto& node = r.node_as<MapQuality>();
  node.insert_truth(wall_depth(3.0f), identity());
  Score s;
  std::string error;
  ASSERT_TRUE(node.score(map_at(3.0f), s, error)) << error;
  ASSERT_GT(s.truth_occupied, 500);  // the wall's cells in view (about 3.8 x 2.9 m at 3 m)
  EXPECT_GT(s.recalled_tolerant, 0.2 * s.truth_occupied);  // the map's wall is 3 x 2 m
  EXPECT_GE(s.recalled_tolerant, s.recalled);
  EXPECT_GT(s.map_occupied, 500);
  EXPECT_LT(s.truly_free, s.map_occupied / 10);  // the wall's own cells; a few at cell edges
  EXPECT_EQ(s.truly_free_tolerant, 0);

  ASSERT_TRUE(node.score(map_at(1.5f), s, error)) << error;
  EXPECT_EQ(s.recalled, 0);
  EXPECT_GT(s.map_occupied, 500);
  // cells 1.5 m before a wall at 3 m are free where the camera saw them (its view is 1.9 x 1.4 m
  // there, the map's square 3 x 2 m: the rest was never observed)
  EXPECT_GT(s.truly_free, s.map_occupied / 2);
  EXPECT_EQ(s.truly_free + s.unobserved, s.map_occupied);
  EXPECT_EQ(s.truly_free_tolerant, s.truly_free);

  ASSERT_TRUE(node.score(map_at(-1.0f), s, error)) << error;  // behind the camera
  EXPECT_EQ(s.truly_free, 0);
  EXPECT_EQ(s.unobserved, s.map_occupied);
}

TEST(MapQuality, BadMapsAreNotScored) {
  auto r = dfg::testing::NodeRunner::of<MapQuality>({});
  auto& node = r.node_as<MapQuality>();
  Score s;
  std::string error;
  auto m = map_at(3.0f);
  m.data.assign(10, 'x');
  EXPECT_FALSE(node.score(m, s, error));
  EXPECT_NE(error.find("not an OctoMap"), std::string::npos);
  EXPECT_FALSE(node.score(map_at(3.0f, 0.2), s, error));
  EXPECT_NE(error.find("resolution"), std::string::npos);
  auto no_voi = map_at(3.0f);
  no_voi.voi_size = {0, 0, 0};
  EXPECT_FALSE(node.score(no_voi, s, error));
}

// Every byte is checked before octomap reads it: a good header over broken tree bits, a node count
// other than the header's and bytes after the tree were read (or misread) before.
TEST(MapQuality, MapsWithBrokenTreeBitsAreNotScored) {
  auto r = dfg::testing::NodeRunner::of<MapQuality>({});
  auto& node = r.node_as<MapQuality>();
  node.insert_truth(wall_depth(3.0f), identity());
  Score s;
  std::string error;
  const auto good = map_at(3.0f);
  ASSERT_TRUE(node.score(good, s, error)) << error;
  const std::string text(good.data.begin(), good.data.end());
  const std::size_t bits = text.find("\ndata\n") + 6;

  auto deep = good;  // every child an inner node: deeper than octomap's 16 levels
  for (std::size_t i = bits; i < deep.data.size(); ++i) deep.data[i] = 0xFF;
  EXPECT_FALSE(node.score(deep, s, error));
  EXPECT_NE(error.find("inner node at the leaf level"), std::string::npos) << error;

  auto truncated = good;
  truncated.data.resize(truncated.data.size() - 3);
  EXPECT_FALSE(node.score(truncated, s, error));
  EXPECT_NE(error.find("data ends inside the tree"), std::string::npos) << error;

  auto longer = good;
  longer.data.push_back(0);
  EXPECT_FALSE(node.score(longer, s, error));
  EXPECT_NE(error.find("bytes left after the tree"), std::string::npos) << error;

  auto miscounted = good;  // the header's size one more than the nodes in the data
  std::string t = text;
  const std::size_t at = t.find("\nsize ") + 6, end = t.find('\n', at);
  t.replace(at, end - at, std::to_string(std::stoll(t.substr(at, end - at)) + 1));
  miscounted.data.assign(t.begin(), t.end());
  EXPECT_FALSE(node.score(miscounted, s, error));
  EXPECT_NE(error.find("node count differs"), std::string::npos) << error;
}

TEST(MapQuality, ScoresEveryMapThroughTheGraphInputs) {
  const std::string path = testing::TempDir() + "/map_quality_test.csv";
  auto r =
      dfg::testing::NodeRunner::of<MapQuality>({{"file", path}, {"every", 1}, {"score_every", 1}});
  feed_wall(r, dfg::from_seconds(0.1));
  EXPECT_EQ(r.counter("depth_inserted"), 1);
  r.push("map", map_at(3.0f));
  r.step();
  auto bad = map_at(3.0f);
  bad.data.assign(3, 'x');
  r.push("map", bad);
  r.step();
  r.stop();
  EXPECT_EQ(r.counter("scored_maps"), 1);
  EXPECT_EQ(r.counter("unscored_maps"), 1);
  std::remove(path.c_str());
}

// frame: drone. The estimate puts the camera 0.5 m behind where it truly is, so the map holds
// the wall at 2.5 m in its frame: cell by cell (world) that is free space before the true wall;
// moved by the pose's error at the map's stamp (drone) it is the wall again.
TEST(MapQuality, DroneFrameMovesTheMapByThePoseError) {
  auto r = dfg::testing::NodeRunner::of<MapQuality>({{"stride", 1}});
  auto& node = r.node_as<MapQuality>();
  node.insert_truth(wall_depth(3.0f), identity());
  auto estimate = identity();
  estimate.T.t = {0, 0, -0.5};
  const auto fe = dfg::map_quality::FrameError::between(estimate, identity());
  Score world, drone;
  std::string error;
  ASSERT_TRUE(node.score(map_at(2.5f), world, error)) << error;
  ASSERT_TRUE(node.score(map_at(2.5f), drone, error, &fe)) << error;
  EXPECT_GT(world.truly_free_tolerant, world.map_occupied / 2);
  EXPECT_EQ(world.recalled_tolerant, 0);
  ASSERT_GT(drone.map_occupied, 500);
  EXPECT_EQ(drone.truly_free_tolerant, 0);
  EXPECT_GT(drone.recalled_tolerant, 0.2 * drone.truth_occupied);
  // a rotation too: the estimate turned 10 deg about y, the map's wall turned with it
  auto turned = identity();
  const double a = 10.0 * M_PI / 180.0;
  turned.T.R = {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)};
  const auto back = dfg::map_quality::FrameError::between(turned, identity());
  const octomap::point3d p(0.3f, -0.2f, 3.0f);
  const octomap::point3d q = back.inverse(back.apply(p));
  EXPECT_NEAR(q.x(), p.x(), 1e-5);
  EXPECT_NEAR(q.z(), p.z(), 1e-5);
  // the camera's own axis in the turned frame lands on the true one
  const octomap::point3d ahead = back.apply(octomap::point3d(static_cast<float>(3 * std::sin(a)), 0,
                                                             static_cast<float>(3 * std::cos(a))));
  EXPECT_NEAR(ahead.x(), 0.0, 1e-5);
  EXPECT_NEAR(ahead.z(), 3.0, 1e-5);
}

TEST(MapQuality, DroneFrameNeedsTheEstimateAtTheMapsStamp) {
  auto r = dfg::testing::NodeRunner::of<MapQuality>(
      {{"every", 1}, {"score_every", 1}, {"frame", std::string("drone")}});
  const auto truth = feed_wall(r, dfg::from_seconds(0.1));
  auto m = map_at(2.5f);
  m.stamp = dfg::from_seconds(0.1);
  r.push("map", m);  // no estimate yet: not scored
  r.step();
  EXPECT_EQ(r.counter("unscored_maps"), 1);
  const auto map_after = [&](const dfg::msg::Pose& estimate) {
    r.push("estimate", estimate);
    r.step();
    r.push("map", m);
    r.step();
  };
  auto estimate = identity();
  estimate.T.t = {0, 0, -0.5};
  estimate.stamp = truth.stamp;
  map_after(estimate);
  EXPECT_EQ(r.counter("scored_maps"), 1);
  auto early = m;  // before any estimate
  early.stamp = dfg::from_seconds(0.05);
  r.push("map", early);
  r.step();
  EXPECT_EQ(r.counter("unscored_maps"), 2);
  auto broken = estimate;  // a NaN in the estimate: not scored, never handed to OctoMap
  broken.T.t.x = std::nan("");
  map_after(broken);
  EXPECT_EQ(r.counter("unscored_maps"), 3);
  EXPECT_EQ(r.counter("scored_maps"), 1);
}
