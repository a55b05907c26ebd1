// drone_source's scene parameter: a missing scene file names the places the node looked; a bad
// scene reaches the node's caller with its position. (The scene file format itself is tested in
// libs/sim/test/scene_loader_test.cpp.)
#include <gtest/gtest.h>

#include "dfg/testing.hpp"
#include "drone_source.hpp"
#include "test_util.hpp"

using namespace dfg::drone_source;
using namespace dfg::drone_source::test;

TEST(SceneFile, NodeReportsAMissingSceneFileWithThePlacesItLooked) {
  try {
    dfg::testing::NodeRunner::of<DroneSource>({{"scene", "scenes/no_such_scene.yaml"}});
    FAIL();
  } catch (const std::runtime_error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("scene file 'scenes/no_such_scene.yaml' not found"), std::string::npos) << m;
    // the shipped scenes' folder, found beside the binary (the build tree's share/dfg), not a
    // source-tree path built into the node
    EXPECT_NE(m.find("share/dfg/scenes/no_such_scene.yaml"), std::string::npos) << m;
    EXPECT_EQ(m.find(std::string(DFG_SOURCE_DIR) + "/graphs/"), std::string::npos) << m;
  }
  // a shipped scene by the name a graph in graphs/ gives it, from any working directory
  EXPECT_NO_THROW(
      dfg::testing::NodeRunner::of<DroneSource>({{"scene", "scenes/assisted_weak_pylon.yaml"}}));
  // a bad scene reaches the node's caller with its position
  EXPECT_THROW(dfg::testing::NodeRunner::of<DroneSource>(
                   {{"scene", write_temp("bad2.yaml", "objects: 3\n")}}),
               SceneError);
}
