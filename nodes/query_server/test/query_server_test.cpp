// query_server: walls of known position and extent, turned rectangles, unknown space, bad input.
// The maps are built here directly with OctoMap and serialized as the map message defines
// (the bytes of a .bt file), so these tests do not depend on the map node.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <cstdlib>

#include <cmath>

#include "check_rectangle.hpp"
#include "dfg/testing.hpp"
#include "dfg_map_io/octree_bytes.hpp"
#include "query_server.hpp"

using dfg::msg::MapQuery;
using dfg::msg::MapQueryResult;
using dfg::msg::OccupancyMap;
using dfg::msg::Pose;
using dfg::testing::NodeRunner;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Cells are addressed by their centres; a box [x0, x1] x [y0, y1] x [z0, z1] marks every cell
// whose centre lies inside.
void fill(octomap::OcTree& t, double x0, double x1, double y0, double y1, double z0, double z1,
          bool occupied) {
  const double r = t.getResolution();
  for (double x = std::floor(x0 / r) * r + r / 2; x <= x1; x += r)
    for (double y = std::floor(y0 / r) * r + r / 2; y <= y1; y += r)
      for (double z = std::floor(z0 / r) * r + r / 2; z <= z1; z += r)
        if (x >= x0 && y >= y0 && z >= z0) t.updateNode(x, y, z, occupied);
}

OccupancyMap to_msg(const octomap::OcTree& t, dfg::Nanos stamp) {
  OccupancyMap m;
  m.stamp = stamp;
  m.resolution = t.getResolution();
  m.data = dfg::map_io::tree_to_bytes(t);
  m.voi_center = {0, 0, 0};
  m.voi_size = {5, 5, 5};
  return m;
}

// Known free space in front of the camera (z from -0.3 to z_wall) and a wall: the cells with
// z in [z_wall, z_wall + 0.1) over x in [x0, x1], y in [-1, 1].
OccupancyMap wall_map(double z_wall, double x0 = -1.5, double x1 = 1.5,
                      dfg::Nanos stamp = 1'000'000'000) {
  octomap::OcTree t(0.1);
  fill(t, -1.5, 1.5, -1.0, 1.0, -0.3, z_wall, false);
  fill(t, x0, x1, -1.0, 1.0, z_wall, z_wall + 0.1, true);
  return to_msg(t, stamp);
}

Pose pose(double x = 0, double y = 0, double z = 0,
          std::array<double, 9> R = {1, 0, 0, 0, 1, 0, 0, 0, 1}) {
  Pose p;
  p.stamp = 1;
  p.T.R = R;
  p.T.t = {x, y, z};
  return p;
}

MapQuery query(double alpha_deg = 0, double beta_deg = 0, double d_crit = 2.0,
               dfg::Nanos stamp = 2'000'000'000) {
  MapQuery q;
  q.stamp = stamp;
  q.alpha = alpha_deg * kDeg;
  q.beta = beta_deg * kDeg;
  q.d_crit = d_crit;
  return q;
}

NodeRunner server(const OccupancyMap* map, const Pose& p = pose(), dfg::Value::Map params = {}) {
  auto r = NodeRunner::of<dfg::query_server::QueryServer>(std::move(params));
  if (map) r.push("map", *map);
  r.push("pose", p);
  r.step();
  return r;
}

MapQueryResult ask(NodeRunner& r, const MapQuery& q) {
  auto res = r.call<MapQueryResult>("collision_check", q);
  EXPECT_TRUE(res.ok()) << res.error;
  return res.ok() ? *res : MapQueryResult{};
}

}  // namespace

TEST(QueryServer, WallAheadCoveringTheRectangleIsHitEverywhere) {
  const auto map = wall_map(1.5);
  auto r = server(&map);
  const auto res = ask(r, query(0, 0, 2.0));
  EXPECT_EQ(res.rays, 50);  // 1.0 x 0.5 m at 0.1 m
  EXPECT_EQ(res.hits, 50);
  EXPECT_DOUBLE_EQ(res.hit_rate, 1.0);
  EXPECT_NEAR(res.median_distance, 1.5, 0.1);
  EXPECT_NEAR(res.median_distance, 1.5,
              1e-9);  // the distance where the rays enter the wall's cells
  EXPECT_EQ(res.stamp, 2'000'000'000);
  EXPECT_EQ(res.query_stamp, 2'000'000'000);
  EXPECT_EQ(res.map_stamp, 1'000'000'000);
  EXPECT_EQ(res.map_age, 1'000'000'000);
  EXPECT_FALSE(res.map_empty);
  EXPECT_EQ(res.unknown, 0);  // not asked for
}

TEST(QueryServer, WallBeyondTheCriticalDistanceIsNoHit) {
  const auto map = wall_map(3.0);
  auto r = server(&map);
  auto res = ask(r, query(0, 0, 2.0));
  EXPECT_EQ(res.hits, 0);
  EXPECT_DOUBLE_EQ(res.hit_rate, 0.0);
  EXPECT_EQ(res.median_distance, 0.0);
  res = ask(r, query(0, 0, 3.5));  // further out it is seen
  EXPECT_DOUBLE_EQ(res.hit_rate, 1.0);
  EXPECT_NEAR(res.median_distance, 3.0, 1e-9);
  res = ask(r, query(0, 0, 3.0));  // entering at exactly d_crit is not closer than d_crit
  EXPECT_DOUBLE_EQ(res.hit_rate, 0.0);
}

TEST(QueryServer, WallCoveringHalfTheRectangleGivesHalfTheRays) {
  const auto map = wall_map(1.5, 0.0, 1.5);  // only right of the camera (x > 0)
  auto r = server(&map);
  const auto res = ask(r, query());
  EXPECT_EQ(res.hits, 25);
  EXPECT_DOUBLE_EQ(res.hit_rate, 0.5);
  EXPECT_NEAR(res.median_distance, 1.5, 1e-9);
}

TEST(QueryServer, MedianOfTwoDistancesIsTheirMean) {
  octomap::OcTree t(0.1);
  fill(t, -1.5, 0.0, -1.0, 1.0, 1.5, 1.6, true);  // left half at 1.5 m
  fill(t, 0.0, 1.5, -1.0, 1.0, 1.0, 1.1, true);   // right half at 1.0 m
  const auto map = to_msg(t, 1);
  auto r = server(&map);
  const auto res = ask(r, query());
  EXPECT_EQ(res.hits, 50);
  EXPECT_NEAR(res.median_distance, 1.25, 1e-9);
}

TEST(QueryServer, AlphaNinetyDegreesLooksSidewaysAndBetaUp) {
  octomap::OcTree t(0.1);
  fill(t, -1.6, -1.5, -1.0, 1.0, -1.0, 2.5, true);  // a wall 1.5 m to the left (camera -x)
  fill(t, -1.0, 1.0, -1.6, -1.5, -1.0, 1.0, true);  // a ceiling 1.5 m above (camera -y)
  const auto map = to_msg(t, 1);
  auto r = server(&map);
  auto res = ask(r, query(90, 0));
  EXPECT_DOUBLE_EQ(res.hit_rate, 1.0);
  EXPECT_NEAR(res.median_distance, 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(ask(r, query(-90, 0)).hit_rate, 0.0);  // to the right: nothing
  EXPECT_DOUBLE_EQ(ask(r, query(0, 0)).hit_rate, 0.0);    // ahead: nothing
  res = ask(r, query(0, 90));
  EXPECT_DOUBLE_EQ(res.hit_rate, 1.0);
  EXPECT_NEAR(res.median_distance, 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(ask(r, query(0, -90)).hit_rate, 0.0);
  // 45 degrees left: the wall is 1.5 / cos(45) = 2.12 m away along the middle rays; the
  // rectangle is turned too, so the rays from its ends meet it from 1.67 to 2.57 m
  res = ask(r, query(45, 0, 3.0));
  EXPECT_DOUBLE_EQ(res.hit_rate, 1.0);
  EXPECT_NEAR(res.median_distance, 1.5 * std::sqrt(2.0), 1e-6);
  EXPECT_DOUBLE_EQ(ask(r, query(45, 0, 2.0)).hit_rate, 0.4);  // the 4 columns with 2.12 + s < 2 m
}

TEST(QueryServer, RectangleGeometryFollowsTheDefinition) {
  dfg::msg::Transform T;  // identity: looks along +z of W
  auto rect = dfg::query_server::check_rectangle(T, 90 * kDeg, 0, 1.0, 0.5, 0.1,
                                                 dfg::query_server::RectangleFrame::kCamera);
  EXPECT_NEAR(rect.direction[0], -1, 1e-12);  // left
  EXPECT_NEAR(rect.width_axis[2], 1, 1e-12);  // the rectangle's width now runs along +z
  rect = dfg::query_server::check_rectangle(T, 0, 30 * kDeg, 1.0, 0.5, 0.1,
                                            dfg::query_server::RectangleFrame::kCamera);
  EXPECT_NEAR(rect.direction[1], -0.5, 1e-12);  // up is -y
  EXPECT_NEAR(rect.direction[2], std::sqrt(3.0) / 2, 1e-12);
  ASSERT_EQ(rect.starts.size(), 50u);
  for (const auto& s :
       rect.starts) {  // starts lie in the plane through the centre normal to the rays
    EXPECT_NEAR(s[0] * rect.direction[0] + s[1] * rect.direction[1] + s[2] * rect.direction[2], 0,
                1e-12);
    EXPECT_LE(std::abs(s[0]), 0.45 + 1e-12);
  }
}

TEST(QueryServer, TheReplySaysWhichVolumeWasChecked) {
  const auto map = wall_map(1.5);
  auto r = server(&map, pose(0.5, 0, 0));
  auto res = ask(r, query(90, 0, 2.0));  // 90 deg left: along the camera's -x
  EXPECT_FALSE(res.volume.corridor);
  EXPECT_DOUBLE_EQ(res.volume.origin.x, 0.5);
  EXPECT_NEAR(res.volume.direction.x, -1, 1e-12);
  EXPECT_NEAR(res.volume.direction.z, 0, 1e-12);
  EXPECT_NEAR(res.volume.width_axis.z, 1, 1e-12);  // the rectangle turned with the rays
  EXPECT_DOUBLE_EQ(res.volume.length, 2.0);
  EXPECT_DOUBLE_EQ(res.volume.width, 1.0);
  EXPECT_DOUBLE_EQ(res.volume.height, 0.5);
  MapQuery q = query(0, 0, 1.8);
  q.mode = MapQuery::Mode::kCorridor;
  q.radius = 0.3;
  res = ask(r, q);
  EXPECT_TRUE(res.volume.corridor);
  EXPECT_NEAR(res.volume.direction.z, 1, 1e-12);
  EXPECT_DOUBLE_EQ(res.volume.length, 1.8);
  EXPECT_DOUBLE_EQ(res.volume.radius, 0.3);
  // without a pose there is no volume
  auto blind = NodeRunner::of<dfg::query_server::QueryServer>();
  blind.push("map", map);
  blind.step();
  EXPECT_EQ(ask(blind, query()).volume.length, 0.0);
}

TEST(QueryServer, ThePoseTurnsTheRectangle) {
  // the camera yawed 90 degrees left in W: its z axis points along -x of W
  const std::array<double, 9> yaw_left{0, 0, -1, 0, 1, 0, 1, 0, 0};
  octomap::OcTree t(0.1);
  fill(t, -1.6, -1.5, -1.0, 1.0, -1.0, 1.0, true);  // wall at x = -1.5 in W
  const auto map = to_msg(t, 1);
  auto r = server(&map, pose(0, 0, 0, yaw_left));
  EXPECT_DOUBLE_EQ(ask(r, query(0, 0)).hit_rate, 1.0);
  EXPECT_DOUBLE_EQ(ask(r, query(-90, 0)).hit_rate, 0.0);
  // moving the drone 1 m towards the wall shortens the distance by 1 m
  r.push("pose", pose(-1.0, 0, 0, yaw_left));
  r.step();
  EXPECT_NEAR(ask(r, query(0, 0)).median_distance, 0.5, 1e-9);
}

TEST(QueryServer, LevelFrameIgnoresThePitchOfTheDrone) {
  // a band of wall 1.5 m ahead at camera height only (y in [-0.3, 0.3])
  octomap::OcTree t(0.1);
  fill(t, -1.5, 1.5, -0.3, 0.3, 1.5, 1.6, true);
  const auto map = to_msg(t, 1);
  const double c = std::cos(30 * kDeg), s = std::sin(30 * kDeg);
  // camera pitched 30 degrees down: its z axis is (0, sin 30, cos 30) in W (y is down)
  const std::array<double, 9> pitched{1, 0, 0, 0, c, s, 0, -s, c};
  auto cam = server(&map, pose(0, 0, 0, pitched));
  EXPECT_DOUBLE_EQ(ask(cam, query()).hit_rate, 0.0);  // looks below the band
  auto level = server(&map, pose(0, 0, 0, pitched), {{"rectangle_frame", "level"}});
  EXPECT_DOUBLE_EQ(ask(level, query()).hit_rate, 1.0);
}

TEST(QueryServer, EmptyMapIsNoHitAndUnexplored) {
  auto r = server(nullptr);  // no map message yet
  auto q = query();
  auto res = ask(r, q);
  EXPECT_EQ(res.rays, 50);
  EXPECT_DOUBLE_EQ(res.hit_rate, 0.0);
  EXPECT_TRUE(res.map_empty);
  EXPECT_EQ(res.map_stamp, 0);
  EXPECT_EQ(res.map_age, q.stamp);
  EXPECT_EQ(res.unknown, 0);
  q.unknown_is_unsafe = true;
  res = ask(r, q);
  EXPECT_DOUBLE_EQ(res.hit_rate, 0.0);
  EXPECT_EQ(res.unknown, 50);
  EXPECT_DOUBLE_EQ(res.unknown_rate, 1.0);
  // an empty map message (a reset) is the same
  OccupancyMap empty;
  empty.stamp = 5;
  r.push("map", empty);
  r.step();
  res = ask(r, q);
  EXPECT_TRUE(res.map_empty);
  EXPECT_EQ(res.map_stamp, 5);
  EXPECT_DOUBLE_EQ(res.unknown_rate, 1.0);
  // and so are the bytes of a tree without nodes (a header, no tree bits: octomap's own reader
  // would read a root from nothing)
  const auto no_nodes = to_msg(octomap::OcTree(0.1), 7);
  r.push("map", no_nodes);
  r.step();
  res = ask(r, q);
  EXPECT_EQ(r.counter("dropped_bad_map"), 0);
  EXPECT_TRUE(res.map_empty);
  EXPECT_EQ(res.map_stamp, 7);
  EXPECT_DOUBLE_EQ(res.unknown_rate, 1.0);
}

TEST(QueryServer, UnknownAwareModeTellsExploredFromUnexplored) {
  octomap::OcTree t(0.1);
  fill(t, -1.0, 1.0, -1.0, 1.0, -0.3, 1.0, false);  // free up to 1 m ahead, unknown beyond
  const auto map = to_msg(t, 1);
  auto r = server(&map);
  auto q = query(0, 0, 2.0);
  q.unknown_is_unsafe = true;
  auto res = ask(r, q);
  EXPECT_DOUBLE_EQ(res.hit_rate, 0.0);
  EXPECT_DOUBLE_EQ(res.unknown_rate, 1.0);  // every ray enters unknown space at 1 m < 2 m
  q.d_crit = 0.9;
  res = ask(r, q);
  EXPECT_DOUBLE_EQ(res.unknown_rate, 0.0);  // explored up to d_crit
  // with a wall right after the free space the rays hit before any unknown cell
  const auto walled = wall_map(1.5);
  r.push("map", walled);
  r.step();
  q.d_crit = 2.0;
  res = ask(r, q);
  EXPECT_DOUBLE_EQ(res.hit_rate, 1.0);
  EXPECT_DOUBLE_EQ(res.unknown_rate, 0.0);
}

TEST(QueryServer, BadInputIsCountedNeverACrash) {
  const auto map = wall_map(1.5);
  {  // no pose yet: a fail-safe reply (rays 0, HR 1)
    auto r = NodeRunner::of<dfg::query_server::QueryServer>();
    r.push("map", map);
    r.step();
    const auto res = ask(r, query());
    EXPECT_EQ(res.rays, 0);
    EXPECT_DOUBLE_EQ(res.hit_rate, 1.0);
    EXPECT_EQ(r.counter("failsafe_no_pose"), 1);
  }
  auto r = server(&map);
  // a NaN pose is dropped, the last good one stays
  r.push("pose", pose(NAN, 0, 0));
  r.step();
  EXPECT_EQ(r.counter("dropped_bad_pose"), 1);
  EXPECT_DOUBLE_EQ(ask(r, query()).hit_rate, 1.0);
  // bad requests
  for (auto q : {query(NAN), query(0, 0, -1.0), query(0, 0, INFINITY)}) {
    const auto res = ask(r, q);
    EXPECT_EQ(res.rays, 0);
    EXPECT_DOUBLE_EQ(res.hit_rate, 1.0);
  }
  auto huge = query();
  huge.width = 1e5;
  EXPECT_EQ(ask(r, huge).rays, 0);
  auto flat = query();
  flat.height = 0;
  EXPECT_EQ(ask(r, flat).rays, 0);
  EXPECT_EQ(r.counter("failsafe_bad_request"), 5);
  // corrupt maps are refused and the previous map stays
  auto truncated = map;
  truncated.data.resize(truncated.data.size() - 3);
  auto garbage = map;
  for (std::size_t i = garbage.data.size() - 40; i < garbage.data.size(); ++i)
    garbage.data[i] = 0xFF;
  auto header = map;
  header.data[2] = 'X';
  OccupancyMap noise;
  noise.data.assign(1000, 0xFF);
  for (const auto* bad : {&truncated, &garbage, &header, &noise}) {
    r.push("map", *bad);
    r.step();
  }
  EXPECT_EQ(r.counter("dropped_bad_map"), 4);
  EXPECT_DOUBLE_EQ(ask(r, query()).hit_rate, 1.0);
  // a pose far away from the map: its rays see nothing known
  r.push("pose", pose(500, 0, 0));
  r.step();
  auto q = query();
  q.unknown_is_unsafe = true;
  auto res = ask(r, q);
  EXPECT_DOUBLE_EQ(res.hit_rate, 0.0);
  EXPECT_DOUBLE_EQ(res.unknown_rate, 1.0);
  EXPECT_EQ(r.counter("pose_outside_map"), 1);
  // and beyond the map's extent (+-3276.8 m): fail-safe
  r.push("pose", pose(1e6, 0, 0));
  r.step();
  res = ask(r, q);
  EXPECT_EQ(res.rays, 0);
  EXPECT_EQ(r.counter("failsafe_out_of_extent"), 1);
  // near the edge of the extent, rays that leave the tree count as unknown space
  r.push("pose", pose(3276.5, 0, 0, {0, 0, 1, 0, 1, 0, -1, 0, 0}));  // looking along +x
  r.step();
  res = ask(r, q);
  EXPECT_EQ(res.rays, 50);
  EXPECT_DOUBLE_EQ(res.unknown_rate, 1.0);
}

TEST(QueryServer, PluginRegistersTheNodeType) {
  const char* dir = std::getenv("DFG_PLUGIN_PATH");  // set by ctest
  if (!dir) GTEST_SKIP() << "DFG_PLUGIN_PATH not set (run through ctest)";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(std::string(dir) + "/libdfg_query_server.so"));
  const auto* t = catalog.find("query_server");
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->contract.find_input("map"), nullptr);
  EXPECT_NE(t->contract.find_input("pose"), nullptr);
  EXPECT_NE(t->contract.find_service("collision_check"), nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
}

// A map sent as a full tree (map node `encoding: ot`) says how sure it is of a cell: the
// corridor's nearest occupied cell comes with its probability and the hits behind it (its
// log-odds over the map's l_occ); the same map as a binary tree (.bt) says neither (0).
TEST(QueryServer, AFullTreeMapTellsHowSureTheNearestCellIs) {
  octomap::OcTree t(0.1);
  t.setProbHit(1.0 / (1.0 + std::exp(-0.4)));  // the map node's default l_occ
  fill(t, -1.5, 1.5, -1.0, 1.0, -0.3, 1.2, false);
  for (int k = 0; k < 3; ++k) t.updateNode(0.05, 0.05, 1.25, true);  // 3 hits: log-odds 1.2
  OccupancyMap full = to_msg(t, 1'000'000'000);
  full.data = dfg::map_io::tree_to_bytes(t, true);
  MapQuery q = query(0, 0, 2.0);
  q.mode = MapQuery::Mode::kCorridor;
  q.radius = 0.3;
  auto r = server(&full, pose());
  auto res = ask(r, q);
  EXPECT_EQ(res.occupied, 1);
  EXPECT_NEAR(res.nearest_distance, 1.2, 0.051);
  EXPECT_EQ(res.nearest_observations, 3);
  EXPECT_NEAR(res.nearest_probability, 1.0 / (1.0 + std::exp(-1.2)), 1e-6);
  const OccupancyMap binary = to_msg(t, 1'000'000'000);
  auto b = server(&binary, pose());
  res = ask(b, q);
  EXPECT_EQ(res.occupied, 1);
  EXPECT_EQ(res.nearest_observations, 0) << "not known from a .bt";
  EXPECT_EQ(res.nearest_probability, 0.0);
}
