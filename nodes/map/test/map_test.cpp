// map node: walls of known position, clamping, cropping, insert order, bad input.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <unistd.h>
#include <cstdlib>

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>

#include "dfg/testing.hpp"
#include "dfg_map_io/octree_bytes.hpp"
#include "local_octree.hpp"
#include "map.hpp"

using dfg::msg::OccupancyMap;
using dfg::msg::PointCloud;
using dfg::msg::Pose;
using dfg::msg::Trigger;
using dfg::testing::NodeRunner;

namespace {

// A wall z = z0 with two points per 0.1 m cell, x, y in [-1, 1], seen from two cameras 0.2 m
// apart at `centre`.
PointCloud wall_z(double z0, dfg::Nanos stamp, dfg::msg::Vec3 centre = {0, 0, 0}) {
  PointCloud c;
  c.stamp = stamp;
  c.origins = {{centre.x - 0.1, centre.y, centre.z}, {centre.x + 0.1, centre.y, centre.z}};
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 40; ++k)
      c.points.push_back({static_cast<float>(-0.975 + 0.05 * i),
                          static_cast<float>(-0.975 + 0.05 * k), static_cast<float>(z0)});
  return c;
}

// A wall x = x0, y in [-1, 1], z in [0.5, 2.5].
PointCloud wall_x(double x0, dfg::Nanos stamp) {
  PointCloud c;
  c.stamp = stamp;
  c.origins = {{-0.1, 0, 0}, {0.1, 0, 0}};
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 40; ++k)
      c.points.push_back({static_cast<float>(x0), static_cast<float>(-0.975 + 0.05 * i),
                          static_cast<float>(0.525 + 0.05 * k)});
  return c;
}

Pose pose_at(double x, double y, double z, dfg::Nanos stamp = 1) {
  Pose p;
  p.stamp = stamp;
  p.T.t = {x, y, z};
  return p;
}

// The published bytes as the query server reads them (every byte checked; throws when bad).
std::unique_ptr<octomap::OcTree> decode(const OccupancyMap& m) {
  if (m.data.empty()) return std::make_unique<octomap::OcTree>(m.resolution);
  return dfg::map_io::tree_from_bytes(m.data);
}

// A .ot file keeps the log-odds (a .bt file only free/occupied).
std::unique_ptr<octomap::OcTree> saved_tree(NodeRunner& r, const std::string& path) {
  Trigger t;
  t.reason = path;
  r.push("save", t);
  r.step();
  std::unique_ptr<octomap::AbstractOcTree> a(octomap::AbstractOcTree::read(path));
  std::filesystem::remove(path);
  return std::unique_ptr<octomap::OcTree>(dynamic_cast<octomap::OcTree*>(a.release()));
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("dfg_map_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

NodeRunner mapper(dfg::Value::Map params = {}) {
  auto r = NodeRunner::of<dfg::map::Map>(std::move(params));
  r.push("pose", pose_at(0, 0, 0));
  return r;
}

float log_odds(const octomap::OcTree& t, double x, double y, double z) {
  auto* n = t.search(x, y, z);
  return n ? n->getLogOdds() : NAN;
}

// Compares every leaf cell in the box [lo, hi] of two trees: same known cells, same log-odds.
::testing::AssertionResult same_cells(const octomap::OcTree& a, const octomap::OcTree& b,
                                      octomap::point3d lo, octomap::point3d hi, float tol) {
  const auto klo = a.coordToKey(lo), khi = a.coordToKey(hi);
  long known = 0;
  for (unsigned x = klo[0]; x <= khi[0]; ++x)
    for (unsigned y = klo[1]; y <= khi[1]; ++y)
      for (unsigned z = klo[2]; z <= khi[2]; ++z) {
        const octomap::OcTreeKey k(x, y, z);
        auto* na = a.search(k);
        auto* nb = b.search(k);
        if (!na != !nb)
          return ::testing::AssertionFailure()
                 << "cell " << a.keyToCoord(k) << " known in only one tree";
        if (!na) continue;
        ++known;
        if (std::abs(na->getLogOdds() - nb->getLogOdds()) > tol)
          return ::testing::AssertionFailure() << "cell " << a.keyToCoord(k) << ": "
                                               << na->getLogOdds() << " vs " << nb->getLogOdds();
      }
  if (known == 0) return ::testing::AssertionFailure() << "no known cell in the box";
  return ::testing::AssertionSuccess() << known << " cells equal";
}

std::size_t count_nodes(const octomap::OcTree& t) {
  std::size_t n = 0;
  for (auto it = t.begin_tree(), end = t.end_tree(); it != end; ++it) ++n;
  return n;
}

}  // namespace

TEST(Map, WallAtTwoMetresIsOccupiedAndTheRaysAreFree) {
  auto r = mapper();
  r.push("cloud", wall_z(2.0, 100));
  r.step();
  auto m = r.last<OccupancyMap>("map");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stamp, 100);
  EXPECT_DOUBLE_EQ(m->resolution, 0.1);
  EXPECT_EQ(m->occupied_cells, 400);  // the wall covers 20 x 20 cells of 0.1 m
  EXPECT_EQ(m->clouds, 1u);
  auto t = decode(*m);
  int occupied = 0, free = 0, unknown_behind = 0;
  for (int i = 0; i < 20; ++i)
    for (int k = 0; k < 20; ++k) {
      const double x = -0.95 + 0.1 * i, y = -0.95 + 0.1 * k;
      auto* wall = t->search(x, y, 2.05);
      occupied += wall && t->isNodeOccupied(wall);
      auto* mid = t->search(x / 2, y / 2, 1.0);  // halfway along the ray from the cameras
      free += mid && !t->isNodeOccupied(mid);
      unknown_behind += t->search(x, y, 2.25) == nullptr;
    }
  EXPECT_EQ(occupied, 400);
  EXPECT_EQ(free, 400);
  EXPECT_EQ(unknown_behind, 400);
  EXPECT_EQ(t->search(0.0, 0.0, -0.5), nullptr);  // behind the cameras
  EXPECT_EQ(t->search(2.0, 0.0, 1.0), nullptr);   // beside the rays

  // the log-odds of the beam model: each camera adds l_occ at the wall, l_free along its rays
  auto ot = saved_tree(r, temp_path("wall.ot"));
  ASSERT_TRUE(ot);
  EXPECT_NEAR(log_odds(*ot, 0.05, 0.05, 2.05), 0.8, 1e-5);
  EXPECT_NEAR(log_odds(*ot, 0.0, 0.0, 1.0), -0.8, 1e-5);
}

TEST(Map, ClampingHoldsAfterManyInserts) {
  auto r = mapper();
  for (int i = 1; i <= 10; ++i) r.push("cloud", wall_z(2.0, i));
  r.step();
  ASSERT_EQ(r.outputs<OccupancyMap>("map").size(), 10u);
  auto ot = saved_tree(r, temp_path("clamp.ot"));
  ASSERT_TRUE(ot);
  EXPECT_NEAR(log_odds(*ot, 0.05, 0.05, 2.05), 1.4, 1e-5);
  EXPECT_NEAR(log_odds(*ot, 0.0, 0.0, 1.0), -1.4, 1e-5);
  float lo = 0, hi = 0;
  for (auto it = ot->begin_leafs(), end = ot->end_leafs(); it != end; ++it) {
    lo = std::min(lo, it->getLogOdds());
    hi = std::max(hi, it->getLogOdds());
  }
  EXPECT_NEAR(lo, -1.4, 1e-5);
  EXPECT_NEAR(hi, 1.4, 1e-5);
}

TEST(Map, CropRemovesCellsOutsideTheVolumeOfInterestAndKeepsThoseInside) {
  auto r = mapper();
  r.push("cloud", wall_z(2.0, 1));
  r.step();
  // the drone moves 2 m back: the VOI is now z in [-4.5, 0.5]
  r.push("pose", pose_at(0, 0, -2.0, 2));
  r.push("cloud", wall_z(-4.0, 2, {0, 0, -2.0}));
  r.step();
  auto m = r.last<OccupancyMap>("map");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->voi_center.z, -2.0);
  EXPECT_EQ(m->voi_size.z, 5.0);
  auto t = decode(*m);
  EXPECT_EQ(t->search(0.05, 0.05, 2.05), nullptr);  // the old wall is gone
  EXPECT_EQ(t->search(0.0, 0.0, 0.55), nullptr);    // cell centre 0.55 > 0.5
  auto* kept = t->search(0.0, 0.0, 0.45);           // first cloud's free ray, centre 0.45 inside
  ASSERT_NE(kept, nullptr);
  EXPECT_FALSE(t->isNodeOccupied(kept));
  auto* wall = t->search(0.05, 0.05, -3.95);  // the new wall
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(t->isNodeOccupied(wall));
  EXPECT_EQ(m->occupied_cells, 400);
  double zmin, zmax, x0, y0, x1, y1;
  t->getMetricMin(x0, y0, zmin);
  t->getMetricMax(x1, y1, zmax);
  EXPECT_GE(zmin, -4.5 - 1e-6);
  EXPECT_LE(zmax, 0.5 + 1e-6);
}

TEST(Map, CropMatchesACellByCellReferenceAndKeepsTheTreeConsistent) {
  // A tree with pruned free blocks (inserted non-lazily) and scattered occupied cells, cropped
  // by a box whose faces cut through pruned nodes.
  dfg::map::LocalOcTree t(0.1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (double x = -1.6; x < 1.6; x += 0.1)
    for (double y = -1.6; y < 1.6; y += 0.1)
      for (double z = -1.6; z < 1.6; z += 0.1) t.updateNode(x + 0.05, y + 0.05, z + 0.05, false);
  for (int i = 0; i < 3000; ++i) t.updateNode(u(rng), u(rng), u(rng), true);
  t.updateInnerOccupancy();
  const octomap::OcTree before(t);
  const octomap::point3d lo(-0.73f, -1.12f, 0.31f), hi(1.37f, 0.58f, 1.96f);
  const std::size_t removed = t.crop(lo, hi);
  EXPECT_GT(removed, 0u);
  EXPECT_EQ(t.size(), count_nodes(t));  // the node count kept in step with the nodes
  long inside = 0;
  const auto klo = t.coordToKey(-2.1, -2.1, -2.1), khi = t.coordToKey(2.1, 2.1, 2.1);
  for (unsigned x = klo[0]; x <= khi[0]; ++x)
    for (unsigned y = klo[1]; y <= khi[1]; ++y)
      for (unsigned z = klo[2]; z <= khi[2]; ++z) {
        const octomap::OcTreeKey k(x, y, z);
        const auto c = t.keyToCoord(k);
        const bool in = c.x() >= lo.x() && c.x() <= hi.x() && c.y() >= lo.y() && c.y() <= hi.y() &&
                        c.z() >= lo.z() && c.z() <= hi.z();
        auto* now = t.search(k);
        auto* old = before.search(k);
        if (!in) {
          ASSERT_EQ(now, nullptr) << c;
          continue;
        }
        ASSERT_EQ(now == nullptr, old == nullptr) << c;
        if (now) {
          ++inside;
          ASSERT_EQ(now->getLogOdds(), old->getLogOdds()) << c;
        }
      }
  EXPECT_GT(inside, 1000);
  // inner nodes hold the maximum of their children, as updateInnerOccupancy would leave them
  for (auto it = t.begin_tree(), end = t.end_tree(); it != end; ++it) {
    if (it.isLeaf()) continue;
    float mx = -1e9f;
    for (unsigned i = 0; i < 8; ++i)
      if (t.nodeChildExists(&*it, i)) mx = std::max(mx, t.getNodeChild(&*it, i)->getLogOdds());
    ASSERT_EQ(it->getLogOdds(), mx);
  }
  // the serialized form reads back with the same node count
  EXPECT_EQ(dfg::map_io::tree_from_bytes(dfg::map_io::tree_to_bytes(t))->size(), t.size());
  // a box beside everything empties the tree
  t.crop(octomap::point3d(50, 50, 50), octomap::point3d(51, 51, 51));
  EXPECT_EQ(t.size(), 0u);
  EXPECT_EQ(t.getRoot(), nullptr);
}

TEST(Map, InsertOrderOfTwoCloudsGivesTheSameMap) {
  auto ab = mapper(), ba = mapper();
  ab.push("cloud", wall_z(2.0, 1));
  ab.push("cloud", wall_x(1.5, 2));
  ba.push("cloud", wall_x(1.5, 2));
  ba.push("cloud", wall_z(2.0, 1));
  ab.step();
  ba.step();
  auto t1 = saved_tree(ab, temp_path("ab.ot"));
  auto t2 = saved_tree(ba, temp_path("ba.ot"));
  ASSERT_TRUE(t1 && t2);
  // some cells are seen by both clouds: free in one, occupied in the other
  EXPECT_NEAR(log_odds(*t1, 1.45, 0.05, 1.95), log_odds(*t2, 1.45, 0.05, 1.95), 1e-6);
  EXPECT_TRUE(same_cells(*t1, *t2, {-2.5f, -2.5f, -0.5f}, {2.5f, 2.5f, 2.5f}, 1e-5f));
  EXPECT_EQ(ab.last<OccupancyMap>("map")->stamp, 2);  // the newest cloud's stamp, either way
  EXPECT_EQ(ba.last<OccupancyMap>("map")->stamp, 2);
  EXPECT_EQ(ab.last<OccupancyMap>("map")->occupied_cells,
            ba.last<OccupancyMap>("map")->occupied_cells);
}

TEST(Map, TheThreeInsertMethodsGiveTheSameMap) {
  dfg::map::LocalOcTree a(0.1), b(0.1), g(0.1);
  for (auto* t : {&a, &b, &g}) {
    t->setProbHit(1 / (1 + std::exp(-0.4)));
    t->setProbMiss(1 / (1 + std::exp(0.4)));
    t->setClampingThresMin(1 / (1 + std::exp(1.4)));
    t->setClampingThresMax(1 / (1 + std::exp(-1.4)));
  }
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int cloud = 0; cloud < 6; ++cloud) {
    const float cz = 0.3f * cloud;
    octomap::Pointcloud pts;
    for (int i = 0; i < 3000; ++i) {
      // a rough surface 2-6 m ahead (some rays beyond max range)
      const double x = 2.5 * u(rng), y = 1.5 * u(rng);
      pts.push_back(static_cast<float>(x), static_cast<float>(y),
                    static_cast<float>(cz + 4 + 2 * u(rng) * std::abs(x) / 2.5));
    }
    const std::vector<octomap::point3d> origins{{-0.15f, 0, cz}, {0.15f, 0, cz}};
    const octomap::point3d lo(-2.5f, -2.5f, cz - 2.5f), hi(2.5f, 2.5f, cz + 2.5f);
    for (auto* t : {&a, &b, &g}) t->crop(lo, hi);
    a.insert_cloud(pts, origins, 5.0, dfg::map::InsertMethod::kInsertPointCloud);
    b.insert_cloud(pts, origins, 5.0, dfg::map::InsertMethod::kBatch);
    g.insert_cloud(pts, origins, 5.0, dfg::map::InsertMethod::kGrid);
  }
  EXPECT_TRUE(same_cells(a, b, {-3, -3, -2}, {3, 3, 7}, 0.0f));
  EXPECT_TRUE(same_cells(a, g, {-3, -3, -2}, {3, 3, 7}, 0.0f));
  EXPECT_EQ(a.count_cells().occupied, b.count_cells().occupied);
  EXPECT_EQ(a.count_cells().free, b.count_cells().free);
  EXPECT_EQ(a.count_cells().occupied, g.count_cells().occupied);
  EXPECT_EQ(a.count_cells().free, g.count_cells().free);
  // inner nodes agree too (updateInnerOccupancy after the lazy updates)
  EXPECT_EQ(a.getRoot()->getLogOdds(), g.getRoot()->getLogOdds());
}

// The depth filter's form: each point names the one centre it was seen from. A ray is cast from
// that centre only, and a centre named by many points is still one view (one update per cell).
TEST(Map, PointsWithTheirOwnOriginAreCastFromItAlone) {
  PointCloud c;
  c.stamp = 10;
  c.origins = {{-1.0, 0, 0}, {1.0, 0, 0}};
  // a wall z = 2 in two halves: x < 0 seen from the left centre, x > 0 from the right one
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 40; ++k) {
      const float x = static_cast<float>(-0.975 + 0.05 * i);
      c.points.push_back({x, static_cast<float>(-0.975 + 0.05 * k), 2.0f});
      c.origin_index.push_back(x < 0 ? 0u : 1u);
    }
  auto r = mapper();
  r.push("cloud", c);
  r.step();
  ASSERT_TRUE(r.last<OccupancyMap>("map"));
  EXPECT_EQ(r.last<OccupancyMap>("map")->occupied_cells, 400);
  auto ot = saved_tree(r, temp_path("own_origin.ot"));
  ASSERT_TRUE(ot);
  // 1600 points from each centre's 800: one hit, not 800 (nor the 1600 that casting every point
  // from every named centre, once per entry, would give: saturation at once)
  EXPECT_NEAR(log_odds(*ot, -0.45, 0.05, 2.05), 0.4, 1e-5);
  EXPECT_NEAR(log_odds(*ot, 0.45, 0.05, 2.05), 0.4, 1e-5);
  // halfway from the left centre to the left half: free; halfway from the left centre to the
  // right half (a ray that was never cast): unknown
  EXPECT_NEAR(log_odds(*ot, -0.75, 0.05, 1.05), -0.4, 1e-5);
  EXPECT_TRUE(std::isnan(log_odds(*ot, -0.25, 0.05, 1.05)))
      << "no ray from the left centre to the right half";
  EXPECT_TRUE(std::isnan(log_odds(*ot, 0.25, 0.05, 1.05)))
      << "no ray from the right centre to the left half";

  // the same points with origin_index all 0 give the map of the same points under that one
  // centre in the all-points form
  PointCloud one = c, all = c;
  std::fill(one.origin_index.begin(), one.origin_index.end(), 0u);
  all.origin_index.clear();
  all.origins = {c.origins[0]};
  auto a = mapper(), b = mapper();
  a.push("cloud", one);
  b.push("cloud", all);
  a.step();
  b.step();
  auto ta = saved_tree(a, temp_path("one.ot")), tb = saved_tree(b, temp_path("all.ot"));
  ASSERT_TRUE(ta && tb);
  EXPECT_TRUE(same_cells(*ta, *tb, {-2, -2, -1}, {2, 2, 3}, 0.0f));
}

TEST(Map, PointsMoreUncertainThanMaxRangeSigmaAreLeftOut) {
  PointCloud c = wall_z(2.0, 10);
  c.range_sigmas.assign(c.points.size(), 0.02f);
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (c.points[i].x > 0) c.range_sigmas[i] = 0.3f;  // the right half: +-0.3 m
  auto keep = mapper();
  keep.push("cloud", c);
  keep.step();
  EXPECT_EQ(keep.last<OccupancyMap>("map")->occupied_cells, 400) << "0: every point goes in";
  EXPECT_EQ(keep.counter("skipped_uncertain_points"), 0);
  auto r = mapper({{"max_range_sigma", dfg::Value(0.1)}});
  r.push("cloud", c);
  r.step();
  EXPECT_EQ(r.last<OccupancyMap>("map")->occupied_cells, 200);
  EXPECT_EQ(r.counter("skipped_uncertain_points"), 800);
  // all of them too uncertain: nothing to insert, counted as an empty cloud
  std::fill(c.range_sigmas.begin(), c.range_sigmas.end(), 0.5f);
  r.push("cloud", c);
  r.step();
  EXPECT_EQ(r.counter("dropped_empty"), 1);
  EXPECT_EQ(r.outputs<OccupancyMap>("map").size(), 1u);
}

TEST(Map, ResetClearsAndPublishesAnEmptyMap) {
  auto r = mapper();
  r.push("cloud", wall_z(2.0, 1));
  r.step();
  Trigger t;
  t.stamp = 7;
  t.reason = "operator";
  r.push("reset", t);
  r.step();
  auto m = r.last<OccupancyMap>("map");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stamp, 7);
  EXPECT_TRUE(m->data.empty());
  EXPECT_EQ(m->occupied_cells, 0);
  EXPECT_EQ(m->free_cells, 0);
  EXPECT_EQ(m->clouds, 0u);
  EXPECT_EQ(r.counter("resets"), 1);
  r.push("cloud", wall_z(2.0, 8));  // and it maps again afterwards
  r.step();
  EXPECT_EQ(r.last<OccupancyMap>("map")->occupied_cells, 400);
}

// capture_to_map: from a cloud's stamp (its image's capture) to its insertion, on the node's
// clock, once for each cloud newer than the map; an older cloud is inserted but adds nothing.
TEST(Map, CaptureToMapIsObservedForEachNewerCloud) {
  auto r = mapper();
  r.advance_to(dfg::from_millis(130));
  r.push("cloud", wall_z(2.0, dfg::from_millis(100)));
  r.step();
  r.push("cloud", wall_z(2.0, dfg::from_millis(50)));  // older: late from another path
  r.step();
  r.advance_to(dfg::from_millis(200));
  r.push("cloud", wall_z(2.0, dfg::from_millis(180)));
  r.step();
  EXPECT_EQ(r.last<OccupancyMap>("map")->clouds, 3u);
  EXPECT_EQ(r.observed("capture_to_map"),
            (std::vector<dfg::Nanos>{dfg::from_millis(30), dfg::from_millis(20)}));
}

TEST(Map, SavesBinaryOnRequestAndAtShutdown) {
  const std::string bt = temp_path("stop.bt");
  {
    auto r = mapper({{"save_path", bt}});
    r.push("cloud", wall_z(2.0, 1));
    r.push("save", Trigger{});
    r.step();
    EXPECT_EQ(r.counter("saved"), 1);
    octomap::OcTree t(bt);
    auto* n = t.search(0.05, 0.05, 2.05);
    ASSERT_NE(n, nullptr);
    EXPECT_TRUE(t.isNodeOccupied(n));
    std::filesystem::remove(bt);
    r.stop();
    EXPECT_EQ(r.counter("saved"), 2);
    EXPECT_TRUE(std::filesystem::exists(bt));
    std::filesystem::remove(bt);
  }
  auto r = mapper();  // no path anywhere: counted, no crash
  r.push("save", Trigger{});
  r.step();
  EXPECT_EQ(r.counter("save_failed"), 1);
  Trigger bad;
  bad.reason = "/nonexistent/dir/map.bt";
  r.push("save", bad);
  r.step();
  EXPECT_EQ(r.counter("save_failed"), 2);
}

TEST(Map, BadInputIsCountedNeverACrash) {
  auto r = mapper();
  r.push("cloud", PointCloud{});  // empty
  r.step();
  EXPECT_EQ(r.counter("dropped_empty"), 1);

  auto nan = wall_z(2.0, 2);
  nan.points[0] = {NAN, 0, 2};
  nan.points[1] = {0, INFINITY, 2};
  r.push("cloud", nan);
  r.step();
  EXPECT_EQ(r.counter("dropped_nan_points"), 2);
  ASSERT_EQ(r.outputs<OccupancyMap>("map").size(), 1u);
  EXPECT_EQ(r.last<OccupancyMap>("map")->occupied_cells, 400);

  auto no_origin = wall_z(2.0, 3);
  no_origin.origins.clear();
  r.push("cloud", no_origin);
  auto nan_origin = wall_z(2.0, 4);
  nan_origin.origins = {{NAN, 0, 0}};
  r.push("cloud", nan_origin);
  r.step();
  EXPECT_EQ(r.counter("dropped_no_origins"), 2);

  // a pose far away from where the cloud was seen: not inserted
  r.push("pose", pose_at(1000, 0, 0, 5));
  r.push("cloud", wall_z(2.0, 5));
  r.step();
  EXPECT_EQ(r.counter("dropped_far_from_pose"), 1);
  // a NaN pose is ignored: the VOI stays at the last good pose (1000, 0, 0)
  r.push("pose", pose_at(NAN, 0, 0, 6));
  r.push("cloud", wall_z(2.0, 6));
  r.step();
  EXPECT_EQ(r.counter("dropped_bad_pose"), 1);
  EXPECT_EQ(r.counter("dropped_far_from_pose"), 2);
  // a pose and cloud beyond the octree's extent (+-3276.8 m at 0.1 m): nothing to insert
  r.push("pose", pose_at(1e7, 0, 0, 7));
  r.push("cloud", wall_z(2.0, 7, {1e7, 0, 0}));
  r.step();
  EXPECT_EQ(r.counter("dropped_no_origins"), 3);
  EXPECT_EQ(r.counter("dropped_bad_origins"), 3);  // the NaN one and the two far ones
  // a cloud with points beyond the extent, seen from a camera inside
  r.push("pose", pose_at(3000, 0, 0, 8));
  auto edge = wall_z(2.0, 8, {3000, 0, 0});
  for (auto& p : edge.points) p.x += 3000.0f;
  edge.points[0].x = 4000.0f;
  r.push("cloud", edge);
  r.step();
  EXPECT_EQ(r.counter("dropped_out_of_extent_points"), 1);
  EXPECT_EQ(r.outputs<OccupancyMap>("map").size(), 2u);
  EXPECT_GT(r.last<OccupancyMap>("map")->occupied_cells, 350);
  // per-point fields that disagree with the points: the whole cloud is dropped, counted
  auto short_index = wall_z(2.0, 8);
  short_index.origin_index = {0, 1};
  auto far_index = wall_z(2.0, 8);
  far_index.origin_index.assign(far_index.points.size(), 2u);  // two origins
  auto nan_sigma = wall_z(2.0, 8);
  nan_sigma.range_sigmas.assign(nan_sigma.points.size(), NAN);
  r.push("pose", pose_at(0, 0, 0, 8));
  for (const auto& bad_cloud : {short_index, far_index, nan_sigma}) {
    r.push("cloud", bad_cloud);
    r.step();
  }
  EXPECT_EQ(r.counter("dropped_inconsistent"), 3);
  EXPECT_EQ(r.outputs<OccupancyMap>("map").size(), 2u);
  // points whose one centre is unusable have no ray: left out, counted
  auto orphans = wall_z(2.0, 8);
  orphans.origins[1] = {NAN, 0, 0};
  orphans.origin_index.assign(orphans.points.size(), 0u);
  for (std::size_t i = 0; i < 10; ++i) orphans.origin_index[i] = 1u;
  r.push("cloud", orphans);
  r.step();
  EXPECT_EQ(r.counter("dropped_orphan_points"), 10);
  EXPECT_EQ(r.counter("dropped_bad_origins"), 4);
  EXPECT_EQ(r.outputs<OccupancyMap>("map").size(), 3u);
  // back home, it maps again
  r.push("pose", pose_at(0, 0, 0, 8));
  r.push("cloud", wall_z(2.0, 8));
  r.step();
  EXPECT_EQ(r.last<OccupancyMap>("map")->occupied_cells, 400);
}

TEST(Map, WithoutAPoseTheVolumeOfInterestFollowsTheCameras) {
  auto r = NodeRunner::of<dfg::map::Map>();
  r.push("cloud", wall_z(2.0, 1, {0, 0, 0}));
  r.step();
  auto m = r.last<OccupancyMap>("map");
  ASSERT_TRUE(m);
  EXPECT_EQ(r.counter("voi_from_cloud"), 1);
  EXPECT_EQ(m->occupied_cells, 400);
}

TEST(Map, RejectsABadVolumeOfInterest) {
  EXPECT_THROW(NodeRunner::of<dfg::map::Map>({{"voi_size", std::vector<double>{5, 5}}}),
               dfg::ValueError);
  EXPECT_THROW(NodeRunner::of<dfg::map::Map>({{"voi_size", std::vector<double>{5, 0, 5}}}),
               dfg::ValueError);
}

TEST(Map, PluginRegistersTheNodeType) {
  const char* dir = std::getenv("DFG_PLUGIN_PATH");  // set by ctest
  if (!dir) GTEST_SKIP() << "DFG_PLUGIN_PATH not set (run through ctest)";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(std::string(dir) + "/libdfg_map.so"));
  const auto* t = catalog.find("map");
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->contract.find_input("cloud"), nullptr);
  EXPECT_NE(t->contract.find_input("pose"), nullptr);
  EXPECT_NE(t->contract.find_input("reset"), nullptr);
  EXPECT_NE(t->contract.find_input("save"), nullptr);
  EXPECT_NE(t->contract.find_output("map"), nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
}
