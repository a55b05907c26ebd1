#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "dfg/testing.hpp"
#include "flight_log.hpp"

using dfg::flight::FlightLog;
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
