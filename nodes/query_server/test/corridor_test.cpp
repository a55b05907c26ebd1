// query_server's corridor mode: the cells the drone's body sweeps towards a direction. A single
// occupied cell in it at 1.5 m is found, one just outside radius plus margin is not; a 5 cm pole
// and a cable that the thesis' rectangle barely touches block it; an empty map is all unknown;
// bad requests get the fail-safe reply.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cmath>

#include "corridor.hpp"
#include "dfg/testing.hpp"
#include "dfg_map_io/octree_bytes.hpp"
#include "query_server.hpp"

using dfg::msg::MapQuery;
using dfg::msg::MapQueryResult;
using dfg::msg::OccupancyMap;
using dfg::msg::Pose;
using dfg::testing::NodeRunner;

namespace {

// The camera at the origin of W looking along +z (x right, y down); the map's free space in
// front of it: every cell with |x|, |y| <= 1 and 0 <= z <= 3 observed free.
octomap::OcTree free_room() {
  octomap::OcTree t(0.1);
  for (double x = -0.95; x < 1.0; x += 0.1)
    for (double y = -0.95; y < 1.0; y += 0.1)
      for (double z = 0.05; z < 3.0; z += 0.1) t.updateNode(x, y, z, false);
  return t;
}

void occupy(octomap::OcTree& t, double x, double y, double z, int hits = 3) {
  for (int i = 0; i < hits; ++i) t.updateNode(x, y, z, true);
}

OccupancyMap to_msg(const octomap::OcTree& t) {
  OccupancyMap m;
  m.stamp = 1'000'000'000;
  m.resolution = t.getResolution();
  m.data = dfg::map_io::tree_to_bytes(t);
  m.voi_center = {0, 0, 0};
  m.voi_size = {5, 5, 5};
  return m;
}

MapQuery corridor(double radius = 0.35, double d_crit = 2.0, double alpha = 0) {
  MapQuery q;
  q.stamp = 2'000'000'000;
  q.mode = MapQuery::Mode::kCorridor;
  q.radius = radius;
  q.d_crit = d_crit;
  q.alpha = alpha;
  return q;
}

MapQuery rectangle() {
  MapQuery q;
  q.stamp = 2'000'000'000;
  q.d_crit = 2.0;
  return q;
}

MapQueryResult ask(const octomap::OcTree& t, const MapQuery& q) {
  auto r = NodeRunner::of<dfg::query_server::QueryServer>();
  r.push("map", to_msg(t));
  Pose p;
  p.stamp = 1;
  p.T.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  r.push("pose", p);
  r.step();
  auto res = r.call<MapQueryResult>("collision_check", q);
  EXPECT_TRUE(res.ok()) << res.error;
  return res.ok() ? *res : MapQueryResult{};
}

}  // namespace

TEST(Corridor, AFreeRoomIsFreeToDcrit) {
  const MapQueryResult r = ask(free_room(), corridor());
  // a cylinder of 0.35 m + half a cell's diagonal over 2 m + a diagonal: pi 0.437^2 2.17 / 0.001
  // = 1302 cells' volume
  EXPECT_GT(r.cells, 1100);
  EXPECT_LT(r.cells, 1600);
  EXPECT_EQ(r.occupied, 0);
  EXPECT_DOUBLE_EQ(r.nearest_probability, 0.0);
  // the cells just behind the camera (z < 0) are unknown: the corridor is known free nowhere,
  // but only they are unknown
  EXPECT_GT(r.unknown, 0);
  EXPECT_LT(r.unknown_rate, 0.1);
  EXPECT_EQ(r.free_distance, 0.0);
}

TEST(Corridor, ASingleOccupiedCellAt1_5MIsFound) {
  octomap::OcTree t = free_room();
  occupy(t, 0.05, 0.05, 1.55);
  const MapQueryResult r = ask(t, corridor());
  EXPECT_EQ(r.occupied, 1);
  EXPECT_NEAR(r.nearest_distance, 1.5, 1e-9);  // the cell's near side
  EXPECT_LE(r.free_distance, 1.5);
  // the map message is a binary tree (occupied or free): how sure the map is is not in it
  EXPECT_EQ(r.nearest_probability, 0.0);
  EXPECT_EQ(r.nearest_observations, 0);
  // on a tree with its log-odds, both are reported: 3 hits, and 1
  using dfg::query_server::check_corridor;
  const dfg::query_server::Vec o{0, 0, 0}, z{0, 0, 1};
  const auto c = check_corridor(t, o, z, 2.0, 0.35, true);
  EXPECT_NEAR(c.nearest_probability, t.search(0.05, 0.05, 1.55)->getOccupancy(), 1e-6);
  EXPECT_EQ(c.nearest_observations, 3);
  octomap::OcTree once = free_room();
  occupy(once, 0.05, 0.05, 1.55, 1);
  EXPECT_EQ(check_corridor(once, o, z, 2.0, 0.35, true).nearest_observations, 1);
}

// A lone cell 0.5 m ahead and a post of three cells at 1.5 m: the nearest is the lone cell, the
// third nearest (the query's min_cells 3) the post's near side.
TEST(Corridor, BlockDistanceIsThatOfTheMinCellsThNearestCell) {
  octomap::OcTree t = free_room();
  occupy(t, 0.05, 0.05, 0.55);
  for (double y : {-0.05, 0.05, 0.15}) occupy(t, 0.05, y, 1.55);
  MapQuery q = corridor();
  EXPECT_NEAR(ask(t, q).block_distance, 0.5, 1e-9) << "min_cells 1: the nearest";
  q.min_cells = 3;
  MapQueryResult r = ask(t, q);
  EXPECT_EQ(r.occupied, 4);
  EXPECT_NEAR(r.nearest_distance, 0.5, 1e-9);
  EXPECT_NEAR(r.block_distance, 1.5, 1e-9);
  q.min_cells = 5;  // more than are occupied: no block distance
  EXPECT_EQ(ask(t, q).block_distance, 0.0);
}

TEST(Corridor, ACellJustOutsideRadiusPlusMarginIsNot) {
  // radius 0.35: a cell whose centre is 0.35 + 0.1 + half a diagonal away is outside; one whose
  // near side touches 0.35 is in
  octomap::OcTree out = free_room();
  occupy(out, 0.55, 0.05, 1.55);  // centre 0.552 m from the axis: > 0.35 + 0.087
  EXPECT_EQ(ask(out, corridor()).occupied, 0);
  octomap::OcTree touch = free_room();
  occupy(touch, 0.35, 0.05, 1.55);  // centre 0.354 m: its near side is 0.30 m from the axis
  EXPECT_EQ(ask(touch, corridor()).occupied, 1);
  // and beyond d_crit: not in it
  octomap::OcTree far = free_room();
  occupy(far, 0.05, 0.05, 2.25);
  EXPECT_EQ(ask(far, corridor()).occupied, 0);
}

TEST(Corridor, APoleAndACableBlockItWhereTheRectangleSeesOneColumnOrRow) {
  // a 5 cm pole (one column of cells, floor to ceiling) 1.2 m ahead, 0.2 m to the right
  octomap::OcTree pole = free_room();
  for (double y = -0.95; y < 1.0; y += 0.1) occupy(pole, 0.25, y, 1.25);
  const MapQueryResult c = ask(pole, corridor());
  EXPECT_GT(c.occupied, 0);
  EXPECT_NEAR(c.nearest_distance, 1.2, 1e-9);
  const MapQueryResult rect = ask(pole, rectangle());
  EXPECT_LT(rect.hit_rate, 0.15) << "the thesis' rectangle: one column of ten, under HR_max";
  // a cable across the way at the camera's height, 1.0 m ahead
  octomap::OcTree cable = free_room();
  for (double x = -0.95; x < 1.0; x += 0.1) occupy(cable, x, 0.05, 1.05);
  const MapQueryResult cc = ask(cable, corridor());
  EXPECT_GT(cc.occupied, 0);
  EXPECT_NEAR(cc.nearest_distance, 1.0, 1e-9);
  EXPECT_LT(ask(cable, rectangle()).hit_rate, 0.25) << "one row of five";
}

TEST(Corridor, TheDirectionTurnsIt) {
  // a cell 1.5 m along 45 deg to the left (alpha > 0 turns left: towards -x)
  octomap::OcTree t = free_room();
  const double d = 1.5 / std::sqrt(2.0);
  occupy(t, -d, 0.05, d);
  EXPECT_EQ(ask(t, corridor(0.35, 2.0, 0.0)).occupied, 0);
  const MapQueryResult left = ask(t, corridor(0.35, 2.0, 45.0 * M_PI / 180));
  EXPECT_EQ(left.occupied, 1);
  EXPECT_NEAR(left.nearest_distance, 1.5, 0.08);
}

TEST(Corridor, UnexploredSpaceNearerThanUnknownFromIsNotCounted) {
  // what a camera with a +-29.5 x +-17.6 deg field of view has seen from the origin: the cells
  // inside its frustum, up to 3 m (tan: 0.57, 0.32), but for a hole of 2 x 2 cells 1.8 m ahead
  // on the axis
  octomap::OcTree t(0.1);
  for (double x = -1.95; x < 2.0; x += 0.1)
    for (double y = -1.95; y < 2.0; y += 0.1)
      for (double z = 0.05; z < 3.0; z += 0.1)
        if (std::abs(x) <= 0.57 * z && std::abs(y) <= 0.32 * z &&
            !(std::abs(x) < 0.1 && std::abs(y) < 0.1 && std::abs(z - 1.85) < 0.01))
          t.updateNode(x, y, z, false);
  // the rectangle (1 x 0.5 m): its outer rays start outside the view and enter it 0.8 m ahead;
  // the middle rays find the hole
  MapQuery q = rectangle();
  q.unknown_is_unsafe = true;
  const MapQueryResult all = ask(t, q);
  EXPECT_GT(all.unknown_rate, 0.5);
  q.unknown_from = 0.9;
  const MapQueryResult far = ask(t, q);
  EXPECT_EQ(far.unknown, 4) << "only the rays through the hole at 1.8 m";
  q.unknown_from = 1.95;  // the hole lies wholly before it
  EXPECT_EQ(ask(t, q).unknown, 0);
  // the corridor (radius 0.35 m): its cells beside the camera are unseen until 1.4 m ahead
  MapQuery c = corridor();
  c.unknown_is_unsafe = true;
  const MapQueryResult call = ask(t, c);
  c.unknown_from = 1.5;
  const MapQueryResult cfar = ask(t, c);
  EXPECT_EQ(cfar.cells, call.cells) << "occupied space is looked for in all of it";
  EXPECT_LT(cfar.unknown, call.unknown);
  EXPECT_EQ(cfar.unknown, 4) << "the hole";
  EXPECT_GT(cfar.unknown_rate, 0.0);
  EXPECT_LT(cfar.unknown_rate, 0.01);
  EXPECT_DOUBLE_EQ(cfar.free_distance, 0.0) << "unknown close by still ends the known free way";
  // a negative or non-finite unknown_from is a bad request
  c.unknown_from = -1;
  EXPECT_DOUBLE_EQ(ask(t, c).unknown_rate, 1.0);
  c.unknown_from = std::nan("");
  EXPECT_DOUBLE_EQ(ask(t, c).hit_rate, 1.0);
}

TEST(Corridor, AnEmptyMapIsAllUnknownAndFreeNowhere) {
  auto r = NodeRunner::of<dfg::query_server::QueryServer>();
  OccupancyMap empty;
  empty.stamp = 1;
  empty.resolution = 0.1;
  r.push("map", empty);
  Pose p;
  p.stamp = 1;
  p.T.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  r.push("pose", p);
  r.step();
  auto reply = r.call<MapQueryResult>("collision_check", corridor());
  ASSERT_TRUE(reply.ok());
  EXPECT_TRUE(reply->map_empty);
  EXPECT_GT(reply->cells, 0);
  EXPECT_EQ(reply->unknown, reply->cells);
  EXPECT_DOUBLE_EQ(reply->unknown_rate, 1.0);
  EXPECT_DOUBLE_EQ(reply->free_distance, 0.0);
}

TEST(Corridor, BadRequestsGetTheFailSafeReply) {
  for (double radius : {0.0, -1.0, std::nan("")}) {
    const MapQueryResult r = ask(free_room(), corridor(radius));
    EXPECT_EQ(r.cells, 0) << radius;
    EXPECT_DOUBLE_EQ(r.hit_rate, 1.0) << radius;
  }
  MapQuery odd = corridor();
  odd.mode = static_cast<MapQuery::Mode>(7);
  EXPECT_EQ(ask(free_room(), odd).cells, 0);
  // too many cells for max_rays
  EXPECT_EQ(ask(free_room(), corridor(20.0, 50.0)).cells, 0);
}
