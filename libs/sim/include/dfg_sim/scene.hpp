#pragma once
// The simulated world: named objects made of analytic shapes (infinite plane, rectangle, box,
// truncated cone, capsule), each with a texture, a pose in the simulator frame S (z up) and an
// optional time window (appear_at / disappear_at); the drone's start pose; light and sky; and an
// optional scripted operator. Distance queries give the ground truth for collisions.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dfg_sim/geometry.hpp"
#include "dfg_sim/texture.hpp"

namespace dfg::sim {

enum class ShapeKind : std::uint8_t {
  kPlane,    ///< infinite plane z = 0 (local), solid below, normal +z
  kRect,     ///< rectangle |x| <= a, |y| <= b in the local z = 0 plane, two-sided
  kBox,      ///< box |x| <= a, |y| <= b, |z| <= c (local, centred)
  kCone,     ///< truncated cone (cylinder when a == b): radius a at z = 0, b at z = c, with caps
  kCapsule,  ///< segment (0,0,0)-(0,0,c) swept by radius a (a sphere when c == 0)
};

struct Shape {
  ShapeKind kind = ShapeKind::kPlane;
  Rigid pose;  ///< X_S = pose.R * X_local + pose.t
  double a = 0, b = 0, c = 0;
  int texture = -1;   ///< index into Scene::textures
  int object = -1;    ///< index into Scene::objects
  Vec3 bound_center;  ///< bounding sphere in S (infinite for planes)
  double bound_radius = std::numeric_limits<double>::infinity();
};

struct SceneObject {
  std::string name;
  std::string type;      ///< ground wall box cylinder person frame
  bool obstacle = true;  ///< counted by nearest-obstacle queries (the ground is not, by default)
  double appear_at = -std::numeric_limits<double>::infinity();    ///< s of simulated time
  double disappear_at = std::numeric_limits<double>::infinity();  ///< s
  std::vector<int> shapes;
  bool active(double t) const { return t >= appear_at && t < disappear_at; }
};

struct OperatorCommand {
  double t = 0;  ///< s, when it starts (within the period when the script repeats)
  double vx = 0, vy = 0, vz = 0, yaw_rate = 0;  ///< Q frame, m/s and rad/s
  bool hover = false;
};

/// Timed velocity commands, as an operator with a gamepad would give them.
struct OperatorScript {
  enum class Mode { kAssisted, kDirect };
  bool present = false;
  Mode mode = Mode::kAssisted;  ///< assisted: only published on operator_cmd; direct: also flown
  double rate_hz = 10;          ///< the active command is (re)published at this rate
  double repeat_period = 0;     ///< > 0: the list repeats with this period (s)
  double start = 0;             ///< s: the script begins here (commands' t are relative to it)
  double end = std::numeric_limits<double>::infinity();  ///< s: hover and stop publishing after
  std::vector<OperatorCommand> commands;
  /// The command active at simulated time t; nullptr before the first one and after `end`.
  const OperatorCommand* active(double t) const;
};

struct Scene {
  std::string name = "scene";
  std::string file;  ///< where it was read from ("" for text)
  std::vector<SceneObject> objects;
  std::vector<Shape> shapes;
  /// Per texture index: the texture, or null where it is built when needed (SceneTextures::
  /// kOnDemand: TextureCache builds it from texture_specs) or never (kSkip).
  std::vector<std::shared_ptr<const Texture>> textures;
  std::vector<TextureSpec> texture_specs;  ///< per texture index, as resolved by the loader
  Vec3 start_position{0, 0, 1.0};
  double start_yaw = 0;                                  ///< rad, about S's z
  double duration = 0;                                   ///< s of simulated time; 0: until stopped
  Vec3 sun_direction = normalized(Vec3{0.4, 0.3, 1.0});  ///< towards the light, in S
  double ambient = 0.45;
  Rgb sky_zenith{110, 150, 215}, sky_horizon{205, 215, 228};
  OperatorScript op;
  std::vector<std::string> warnings;  ///< e.g. photo textures that fell back to procedural

  /// Distance from p (in S) to the surface of one shape: negative inside solids.
  static double distance(const Shape& s, const Vec3& p);

  struct Proximity {
    double distance = std::numeric_limits<double>::infinity();  ///< m (surface to p)
    int object = -1;
  };
  /// The nearest active object at time t; obstacles_only leaves out non-obstacles (the ground).
  Proximity nearest(const Vec3& p, double t, bool obstacles_only) const;

  /// Appends a shape owned by object `obj`, computing its bounding sphere.
  int add_shape(Shape s);
};

}  // namespace dfg::sim
