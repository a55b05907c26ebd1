#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "dfg/testing.hpp"
#include "flight_log.hpp"

using dfg::flight_log::FlightLog;
using dfg::testing::NodeRunner;

static dfg::msg::Pose pose_at(dfg::Nanos t, double x, double y, double z) {
  dfg::msg::Pose p;
  p.stamp = t;
  p.T.t = {x, y, z};
  return p;
}

static dfg::msg::GroundTruthState clearance(dfg::Nanos t, double d, bool hit) {
  dfg::msg::GroundTruthState g;
  g.stamp = t;
  g.nearest_distance = d;
  g.collided = hit;
  g.obstacle = hit ? "pylon" : "";
  return g;
}

TEST(FlightLog, SumsUpPathClearanceCollisionsAndError) {
  const std::string path = testing::TempDir() + "/flight_log_test.csv";
  auto r = NodeRunner::of<FlightLog>({{"file", path}});
  // 3 m forward along z in 3 steps; the estimate is 0.3 m off sideways each time
  for (int i = 0; i <= 3; ++i) {
    r.push("truth", pose_at(dfg::from_seconds(i), 0, 0, i));
    r.push("estimate", pose_at(dfg::from_seconds(i), 0.3, 0, i));
    r.step();
  }
  r.push("truth_state", clearance(dfg::from_seconds(1), 0.5, false));
  r.push("truth_state", clearance(dfg::from_seconds(2), 0.0, true));
  r.push("truth_state", clearance(dfg::from_seconds(2.1), 0.0, true));  // same contact
  r.push("truth_state", clearance(dfg::from_seconds(2.5), 0.2, false));
  r.push("truth_state", clearance(dfg::from_seconds(3), 0.0, true));  // a second contact
  r.step();
  r.stop();
  const auto& s = r.node_as<FlightLog>().summary();
  EXPECT_DOUBLE_EQ(s.path_length, 3.0);
  EXPECT_EQ(s.collisions, 2);
  EXPECT_EQ(s.first_collision, "pylon");
  EXPECT_DOUBLE_EQ(s.min_clearance, 0.0);
  EXPECT_NEAR(s.rms_position_error, 0.3, 1e-12);
  EXPECT_EQ(s.final_position.z, 3.0);
  EXPECT_EQ(r.counter("collisions"), 2);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("2.000000,clearance,0,1,"), std::string::npos) << text.str();
  std::remove(path.c_str());
}

// Maps are logged on arrival with their age then (the key-image latency of their newest cloud)
// and size; collision-check replies at their query's stamp with the map age behind them.
TEST(FlightLog, LogsMapsOnArrivalAndCheckRepliesWithTheirMapAge) {
  const std::string path = testing::TempDir() + "/flight_log_map_test.csv";
  auto r = NodeRunner::of<FlightLog>({{"file", path}});
  dfg::msg::OccupancyMap m;
  m.stamp = dfg::from_seconds(1.0);  // its newest cloud's key image
  m.occupied_cells = 1200;
  m.free_cells = 34000;
  m.data.assign(5000, 0);
  m.clouds = 7;
  r.advance_to(dfg::from_seconds(1.25));
  r.push("map", m);
  r.step();
  dfg::msg::MapQueryResult q;
  q.query_stamp = q.stamp = dfg::from_seconds(2.0);
  q.map_stamp = m.stamp;
  q.map_age = q.query_stamp - q.map_stamp;
  q.map_empty = false;
  q.hit_rate = 0.25;
  q.rays = 40;
  q.hits = 10;
  r.push("check", q);
  dfg::msg::MapQueryResult empty;
  empty.query_stamp = empty.stamp = dfg::from_seconds(2.1);
  empty.map_age = empty.query_stamp;  // what the server sends for an empty map
  r.push("check", empty);
  r.step();
  r.stop();
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("1.250000,map,0.25,1200,34000,5000,7,,"), std::string::npos)
      << text.str();
  EXPECT_NE(text.str().find("2.000000,check,1,0.25,0,40,10,0,"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("2.100000,check,nan,0,1,0,0,0,"), std::string::npos) << text.str();
  std::remove(path.c_str());
}
