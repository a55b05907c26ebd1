// The simulator's scene files (libs/sim): every mistake gives `file:line:col: message`; the shipped
// scenes load and place their obstacles where the thesis' experiments had them.
#include <gtest/gtest.h>

#include <filesystem>

#include "dfg_sim/scene_loader.hpp"
#include "temp_files.hpp"

using namespace dfg::sim;
using dfg::test_support::repo_dir;
using dfg::test_support::write_temp;

namespace {

// Loads `text` from a temporary file and returns the error message ("" when it loads).
std::string error_of(const std::string& text) {
  std::string path = write_temp("bad.yaml", text);
  try {
    load_scene_file(path);
  } catch (const SceneError& e) {
    std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << "the message should start with the file: " << msg;
    return msg.substr(path.size());
  }
  return "";
}

}  // namespace

TEST(SceneFile, MistakesAreReportedWithLineAndColumn) {
  // unknown key, at its own position
  std::string e =
      error_of("objects:\n  - name: p\n    type: cylinder\n    radius: 0.3\n    hieght: 1.8\n");
  EXPECT_EQ(e.rfind(":5:5: unknown key 'hieght' in objects[0] 'p'; expected one of: radius, "
                    "radius_top, height,",
                    0),
            0u)
      << e;
  // a string where a number belongs
  e = error_of("objects:\n  - {name: p, type: cylinder, radius: big, height: 1}\n");
  EXPECT_EQ(e.rfind(":2:39: ", 0), 0u) << e;
  EXPECT_NE(e.find("must be a number, not 'big'"), std::string::npos) << e;
  // a missing required field names what is needed
  e = error_of("objects:\n  - {name: p, type: cylinder, radius: 0.3}\n");
  EXPECT_NE(e.find("needs 'height'"), std::string::npos) << e;
  EXPECT_EQ(e.rfind(":2:5: ", 0), 0u) << e;
  // unknown type and texture kind list what is allowed
  e = error_of("objects:\n  - {name: p, type: pyramid}\n");
  EXPECT_NE(e.find("unknown object type 'pyramid'; expected one of: ground, wall, box, cylinder, "
                   "person, frame"),
            std::string::npos)
      << e;
  e = error_of(
      "objects:\n  - {name: p, type: box, size: [1, 1, 1], position: [3, 0, 0], texture: {kind: "
      "fancy}}\n");
  EXPECT_NE(e.find("unknown texture kind 'fancy'"), std::string::npos) << e;
  EXPECT_EQ(e.rfind(":2:80: ", 0), 0u) << e;
  // lists of the wrong length, negative sizes, duplicate names
  EXPECT_NE(error_of("objects:\n  - {name: b, type: box, size: [1, 1]}\n")
                .find("size must be a list of 3 numbers"),
            std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: b, type: box, size: [1, -1, 1], position: [3, 0, 0]}\n")
                .find("must be positive"),
            std::string::npos);
  e = error_of("objects:\n  - {name: a, type: ground}\n  - {name: a, type: ground}\n");
  EXPECT_NE(e.find(":3:12: duplicate object name 'a'"), std::string::npos) << e;
  // the drone may not start inside an object
  e = error_of(
      "drone: {position: [0, 0, 1]}\nobjects:\n  - {name: b, type: box, size: [2, 2, 2]}\n");
  EXPECT_NE(e.find("the drone starts inside object 'b'"), std::string::npos) << e;
  // YAML syntax errors carry the parser's position
  e = error_of("objects:\n  - {name: a, type: ground\n");
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  EXPECT_EQ(e[0], ':');
  // operator commands must be in time order
  e = error_of("objects: []\noperator:\n  commands:\n    - {t: 2, vx: 1}\n    - {t: 1, vx: 0}\n");
  EXPECT_NE(e.find(":5:11: operator.commands[1].t must be later than the previous command's"),
            std::string::npos)
      << e;
  EXPECT_NE(error_of("objects: []\noperator: {mode: auto, commands: [{t: 0}]}\n")
                .find("operator.mode must be"),
            std::string::npos);
  // top level
  EXPECT_NE(error_of("scene: x\n").find("needs 'objects'"), std::string::npos);
  EXPECT_NE(error_of("objcts: []\n").find(":1:1: unknown key 'objcts' in the scene"),
            std::string::npos);
}

TEST(SceneFile, ShippedScenesPlaceTheThesisObstacles) {
  const std::string dir = repo_dir() + "/graphs/scenes/";
  const Vec3 start{0, 0, 1.0};
  auto clearance = [&](const Scene& s, const std::string& name, double t) {
    for (const auto& o : s.objects)
      if (o.name == name) {
        double d = 1e9;
        for (int si : o.shapes)
          d = std::min(d, Scene::distance(s.shapes[static_cast<std::size_t>(si)], start));
        return o.active(t) ? d : -1.0;
      }
    ADD_FAILURE() << "no object " << name;
    return -1.0;
  };
  // 6.5: two pylons about 2 m ahead, side by side (too close to pass between)
  Scene p = load_scene_file(dir + "pylons.yaml");
  EXPECT_NEAR(clearance(p, "pylon_left", 0), 2.1, 0.1);
  EXPECT_NEAR(clearance(p, "pylon_right", 0), 2.1, 0.1);
  EXPECT_EQ(p.nearest({2.3, 0, 1.0}, 0, true).distance < 0.5,
            true);  // the gap between them is narrower than the drone
  // the built-in default is the same scene
  Scene d = load_scene_text(default_scene_text(), "default", "");
  EXPECT_EQ(d.objects.size(), p.objects.size());
  EXPECT_EQ(d.name, "pylons");
  // 6.4.2: the obstacle appears at t0 = 8 s, its face 1.75 m ahead
  Scene e = load_scene_file(dir + "emerging_obstacle.yaml");
  EXPECT_LT(clearance(e, "obstacle", 7.9), 0);
  EXPECT_NEAR(clearance(e, "obstacle", 8.0), 1.75, 1e-9);
  EXPECT_EQ(e.op.mode, OperatorScript::Mode::kDirect);
  // 6.6: four obstacles, 5 m ahead, approached by the operator at 0.5 m/s
  for (auto [file, obj] :
       {std::pair{"assisted_textured_pylon.yaml", "pylon"},
        std::pair{"assisted_weak_pylon.yaml", "pylon"}, std::pair{"assisted_person.yaml", "person"},
        std::pair{"assisted_wiry_frame.yaml", "wiry_model"}}) {
    Scene s = load_scene_file(dir + file);
    EXPECT_NEAR(clearance(s, obj, 0), 5.0, 0.15) << file;
    ASSERT_TRUE(s.op.present) << file;
    EXPECT_EQ(s.op.mode, OperatorScript::Mode::kAssisted) << file;
    const OperatorCommand* c = s.op.active(5.0);
    ASSERT_TRUE(c);
    EXPECT_DOUBLE_EQ(c->vx, 0.5) << file;
  }
}

TEST(SceneFile, DistanceToEachShapeKind) {
  Scene s = load_scene_text(R"(
drone: {position: [0, 0, 1]}
objects:
  - {name: g, type: ground, height: -0.5}
  - {name: w, type: wall, position: [5, 0, 0], yaw_deg: 90, size: [2, 3]}
  - {name: b, type: box, position: [0, 5, 0], size: [1, 2, 3], yaw_deg: 90}
  - {name: c, type: cylinder, position: [-5, 0, 0], radius: 0.5, radius_top: 0.25, height: 2}
)",
                            "inline", "");
  auto dist = [&](const std::string& n, Vec3 p) {
    for (const auto& o : s.objects)
      if (o.name == n) return Scene::distance(s.shapes[static_cast<std::size_t>(o.shapes[0])], p);
    return 1e9;
  };
  EXPECT_NEAR(dist("g", {1, 2, 1}), 1.5, 1e-12);
  EXPECT_NEAR(dist("g", {1, 2, -1}), -0.5, 1e-12);
  EXPECT_NEAR(dist("w", {3, 0, 1}), 2.0, 1e-12);              // in front of the wall
  EXPECT_NEAR(dist("w", {5, 2, 1.5}), 1.0, 1e-12);            // beside its edge (half width 1)
  EXPECT_NEAR(dist("b", {0, 5 + 1.0 + 0.5, 1}), 1.0, 1e-12);  // yawed: its 1 m side runs along y
  EXPECT_NEAR(dist("b", {0, 5, 1.5}), -0.5, 1e-12);           // inside
  EXPECT_NEAR(dist("c", {-5 + 2, 0, 0}), 1.5, 1e-12);         // at the foot, radius 0.5
  EXPECT_NEAR(dist("c", {-5, 0, 3}), 1.0, 1e-12);             // above the top
  double r1 = 0.375;                                          // radius at z = 1
  double slope = std::atan2(0.25, 2.0);
  EXPECT_NEAR(dist("c", {-5 + 2, 0, 1}), (2 - r1) * std::cos(slope), 1e-9);
}
