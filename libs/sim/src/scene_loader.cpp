#include "dfg_sim/scene_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "dfg_sim/rng.hpp"

namespace dfg::sim {

namespace {

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& msg) const {
    std::ostringstream os;
    os << origin_;
    YAML::Mark m = at.Mark();
    if (!m.is_null()) os << ":" << m.line + 1 << ":" << m.column + 1;
    os << ": " << msg;
    throw SceneError(os.str());
  }
  [[noreturn]] void fail_mark(const YAML::Mark& m, const std::string& msg) const {
    std::ostringstream os;
    os << origin_;
    if (!m.is_null()) os << ":" << m.line + 1 << ":" << m.column + 1;
    os << ": " << msg;
    throw SceneError(os.str());
  }

  void keys(const YAML::Node& map, const std::string& what,
            const std::vector<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, what + " must be a map");
    for (auto it = map.begin(); it != map.end(); ++it) {
      std::string k = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(it->first, "unknown key '" + k + "' in " + what + "; expected one of: " + list);
      }
    }
  }

  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, what + " must be a number, not '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, what + " must be finite");
    return v;
  }
  double number(const YAML::Node& map, const char* key, double def, const std::string& what,
                double lo = -1e300, double hi = 1e300) const {
    YAML::Node n = map[key];
    if (!n) return def;
    double v = number(n, what + "." + key);
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << what << "." << key << " = " << v << " is out of range [" << lo << ", " << hi << "]";
      fail(n, os.str());
    }
    return v;
  }
  double positive(const YAML::Node& map, const char* key, double def,
                  const std::string& what) const {
    YAML::Node n = map[key];
    if (!n) {
      if (def > 0) return def;
      fail(map, what + " needs '" + key + "' (a positive number)");
    }
    double v = number(n, what + "." + key);
    if (!(v > 0)) fail(n, what + "." + key + " must be > 0");
    return v;
  }
  bool boolean(const YAML::Node& map, const char* key, bool def, const std::string& what) const {
    YAML::Node n = map[key];
    if (!n) return def;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, what + "." + key + " must be true or false");
    }
  }
  std::string string(const YAML::Node& map, const char* key, const std::string& def,
                     const std::string& what) const {
    YAML::Node n = map[key];
    if (!n) return def;
    if (!n.IsScalar()) fail(n, what + "." + key + " must be a string");
    return n.Scalar();
  }
  std::vector<double> numbers(const YAML::Node& n, std::size_t count,
                              const std::string& what) const {
    if (!n.IsSequence() || n.size() != count) {
      fail(n, what + " must be a list of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i)
      out.push_back(number(n[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }
  Vec3 vec3(const YAML::Node& n, const std::string& what) const {
    auto v = numbers(n, 3, what);
    return {v[0], v[1], v[2]};
  }
  Rgb color(const YAML::Node& n, const std::string& what) const {
    auto v = numbers(n, 3, what);
    for (double c : v)
      if (c < 0 || c > 255) fail(n, what + " components must be in [0, 255]");
    return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
  }

  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

const std::vector<std::string> kTextureKinds = {"flat",  "checker",  "marker", "rich",
                                                "weak",  "bare",     "noise",  "photo",
                                                "shirt", "trousers", "skin"};

struct Builder {
  const Reader& rd;
  Scene& scene;
  std::string folder;
  SceneTextures textures;
  const std::vector<std::string>& photo_folders;

  // A relative photo file: the scene file's folder, then photo_folders, then the working
  // directory; the first that holds it. Unfound, the name is kept and loading the texture fails
  // naming it.
  std::string find_photo(const std::string& f) const {
    namespace fs = std::filesystem;
    if (fs::path(f).is_absolute()) return f;
    std::vector<std::string> bases{folder};
    bases.insert(bases.end(), photo_folders.begin(), photo_folders.end());
    bases.emplace_back(".");
    std::error_code ec;
    for (const auto& b : bases)
      if (!b.empty() && fs::exists(fs::path(b) / f, ec))
        return (fs::path(b) / f).lexically_normal().string();
    return f;
  }

  TextureSpec texture_spec(const YAML::Node& n, const std::string& what, TextureSpec def) const {
    if (!n) return def;
    if (n.IsScalar()) {  // shorthand: texture: rich
      def.kind = n.Scalar();
      if (std::find(kTextureKinds.begin(), kTextureKinds.end(), def.kind) == kTextureKinds.end()) {
        rd.fail(n, unknown_kind(def.kind));
      }
      def.scale = 0;  // the shape's default
      return def;
    }
    rd.keys(n, what,
            {"kind", "color", "color2", "scale", "scale_v", "text", "file", "contrast", "cells",
             "radius", "seed"});
    TextureSpec s = def;
    if (n["kind"]) {
      s.kind = rd.string(n, "kind", s.kind, what);
      if (std::find(kTextureKinds.begin(), kTextureKinds.end(), s.kind) == kTextureKinds.end())
        rd.fail(n["kind"], unknown_kind(s.kind));
      if (s.kind != def.kind) s.scale = 0;
    }
    if (n["color"]) s.color = rd.color(n["color"], what + ".color");
    if (n["color2"]) s.color2 = rd.color(n["color2"], what + ".color2");
    s.scale = n["scale"] ? static_cast<float>(rd.positive(n, "scale", 1, what)) : s.scale;
    s.scale_v = n["scale_v"] ? static_cast<float>(rd.positive(n, "scale_v", 1, what)) : s.scale_v;
    s.text = rd.string(n, "text", s.text, what);
    if (n["file"]) {
      std::string f = rd.string(n, "file", "", what);
      s.file = find_photo(f);
    }
    if (s.kind == "photo" && s.file.empty()) rd.fail(n, what + ": a photo texture needs 'file'");
    s.contrast = static_cast<float>(rd.number(n, "contrast", s.contrast, what, 0, 1));
    s.cells = static_cast<int>(rd.number(n, "cells", s.cells, what, 1, 256));
    s.radius = static_cast<float>(rd.number(n, "radius", s.radius, what, 0.001, 0.5));
    if (n["seed"]) s.seed = static_cast<std::uint64_t>(rd.number(n, "seed", 1, what, 0, 1e15));
    return s;
  }
  static std::string unknown_kind(const std::string& k) {
    std::string list;
    for (const auto& a : kTextureKinds) list += (list.empty() ? "" : ", ") + a;
    return "unknown texture kind '" + k + "'; expected one of: " + list;
  }

  int texture(TextureSpec s, float default_scale, float default_scale_v = 0) {
    if (s.scale <= 0) s.scale = default_scale;
    if (s.scale_v <= 0) s.scale_v = default_scale_v > 0 && s.kind != "photo" ? default_scale_v : 0;
    scene.texture_specs.push_back(s);
    if (textures == SceneTextures::kSkip ||
        (textures == SceneTextures::kOnDemand && s.kind != "photo")) {
      scene.textures.push_back(nullptr);
      return static_cast<int>(scene.textures.size()) - 1;
    }
    std::string warning;
    auto tex = make_texture(s, warning);
    if (!warning.empty()) scene.warnings.push_back(warning);
    scene.textures.push_back(std::move(tex));
    return static_cast<int>(scene.textures.size()) - 1;
  }

  void shape(int obj, ShapeKind kind, const Rigid& pose, double a, double b, double c, int tex) {
    Shape s;
    s.kind = kind;
    s.pose = pose;
    s.a = a;
    s.b = b;
    s.c = c;
    s.texture = tex;
    s.object = obj;
    scene.add_shape(s);
  }

  // A capsule between two points given in the object's frame.
  void beam(int obj, const Rigid& T, const Vec3& p0, const Vec3& p1, double r, int tex) {
    Vec3 d = p1 - p0;
    double len = norm(d);
    Vec3 z = len > 0 ? d / len : Vec3{0, 0, 1};
    Vec3 helper = std::abs(z.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
    Vec3 x = normalized(cross(helper, z));
    Vec3 y = cross(z, x);
    Rigid local{Mat3::from_cols(x, y, z), p0};
    shape(obj, ShapeKind::kCapsule, T * local, r, 0, len, tex);
  }
};

void parse_operator(const Reader& rd, const YAML::Node& n, OperatorScript& op) {
  rd.keys(n, "operator", {"mode", "rate_hz", "repeat_period", "start", "end", "commands"});
  op.present = true;
  std::string mode = rd.string(n, "mode", "assisted", "operator");
  if (mode == "assisted")
    op.mode = OperatorScript::Mode::kAssisted;
  else if (mode == "direct")
    op.mode = OperatorScript::Mode::kDirect;
  else
    rd.fail(n["mode"],
            "operator.mode must be 'assisted' (published on operator_cmd for a controller) or "
            "'direct' (flown by the simulator), not '" +
                mode + "'");
  op.rate_hz = rd.number(n, "rate_hz", 10, "operator", 0.1, 1000);
  op.repeat_period = rd.number(n, "repeat_period", 0, "operator", 0, 1e6);
  op.start = rd.number(n, "start", 0, "operator", 0, 1e9);
  op.end = rd.number(n, "end", std::numeric_limits<double>::infinity(), "operator", 0, 1e300);
  YAML::Node cmds = n["commands"];
  if (!cmds || !cmds.IsSequence() || cmds.size() == 0)
    rd.fail(cmds ? cmds : n,
            "operator.commands must be a non-empty list of {t, vx, vy, vz, yaw_rate_deg, hover}");
  double last = -1;
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    const YAML::Node c = cmds[i];
    std::string what = "operator.commands[" + std::to_string(i) + "]";
    rd.keys(c, what, {"t", "vx", "vy", "vz", "yaw_rate_deg", "hover"});
    if (!c["t"]) rd.fail(c, what + " needs 't' (s, when the command starts)");
    OperatorCommand oc;
    oc.t = rd.number(c, "t", 0, what, 0, 1e9);
    if (oc.t <= last) rd.fail(c["t"], what + ".t must be later than the previous command's");
    if (op.repeat_period > 0 && oc.t >= op.repeat_period)
      rd.fail(c["t"], what + ".t must be below repeat_period");
    last = oc.t;
    oc.vx = rd.number(c, "vx", 0, what, -10, 10);
    oc.vy = rd.number(c, "vy", 0, what, -10, 10);
    oc.vz = rd.number(c, "vz", 0, what, -10, 10);
    oc.yaw_rate = deg2rad(rd.number(c, "yaw_rate_deg", 0, what, -720, 720));
    oc.hover = rd.boolean(c, "hover", false, what);
    op.commands.push_back(oc);
  }
}

void parse_object(const Reader& rd, Builder& b, const YAML::Node& n, std::size_t index,
                  std::set<std::string>& names) {
  std::string what = "objects[" + std::to_string(index) + "]";
  if (!n.IsMap()) rd.fail(n, what + " must be a map with name and type");
  if (!n["type"]) rd.fail(n, what + " needs 'type' (ground, wall, box, cylinder, person or frame)");
  std::string type = rd.string(n, "type", "", what);
  std::string name = rd.string(n, "name", type + "_" + std::to_string(index), what);
  if (!names.insert(name).second)
    rd.fail(n["name"] ? n["name"] : n, "duplicate object name '" + name + "'");
  what += " '" + name + "'";

  const std::vector<std::string> common = {"name",      "type",         "position",
                                           "yaw_deg",   "rpy_deg",      "texture",
                                           "appear_at", "disappear_at", "obstacle"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  std::vector<std::string> allowed;
  if (type == "ground")
    allowed = with({"height"});
  else if (type == "wall")
    allowed = with({"size"});
  else if (type == "box")
    allowed = with({"size"});
  else if (type == "cylinder")
    allowed = with({"radius", "radius_top", "height"});
  else if (type == "person")
    allowed = with({"height", "trousers", "skin"});
  else if (type == "frame")
    allowed = with({"size", "levels", "beam_radius", "diagonals", "beams"});
  else
    rd.fail(n["type"], "unknown object type '" + type +
                           "'; expected one of: ground, wall, box, cylinder, person, frame");
  rd.keys(n, what, allowed);

  SceneObject obj;
  obj.name = name;
  obj.type = type;
  obj.obstacle = rd.boolean(n, "obstacle", type != "ground", what);
  if (n["appear_at"]) obj.appear_at = rd.number(n, "appear_at", 0, what, 0, 1e9);
  if (n["disappear_at"]) obj.disappear_at = rd.number(n, "disappear_at", 0, what, 0, 1e9);
  if (obj.disappear_at <= obj.appear_at)
    rd.fail(n["disappear_at"], what + ".disappear_at must be later than appear_at");
  b.scene.objects.push_back(obj);
  const int oi = static_cast<int>(b.scene.objects.size()) - 1;

  Vec3 pos = n["position"] ? rd.vec3(n["position"], what + ".position") : Vec3{0, 0, 0};
  if (n["position"] && type == "ground")
    rd.fail(n["position"], what + ": a ground plane takes 'height', not 'position'");
  if (n["yaw_deg"] && n["rpy_deg"])
    rd.fail(n["rpy_deg"], what + ": give yaw_deg or rpy_deg, not both");
  Mat3 R;
  if (n["yaw_deg"]) R = rot_z(deg2rad(rd.number(n["yaw_deg"], what + ".yaw_deg")));
  if (n["rpy_deg"]) {
    Vec3 rpy = rd.vec3(n["rpy_deg"], what + ".rpy_deg");
    R = rot_zyx(deg2rad(rpy.z), deg2rad(rpy.y), deg2rad(rpy.x));
  }
  const Rigid T{R, pos};
  TextureSpec tdef;
  tdef.seed = hash_name(name.c_str());
  tdef.scale = 0;

  if (type == "ground") {
    double h = rd.number(n, "height", 0, what);
    tdef.kind = "noise";
    tdef.color = {112, 118, 94};
    TextureSpec ts = b.texture_spec(n["texture"], what + ".texture", tdef);
    int tex = b.texture(ts, 4.0f);
    b.shape(oi, ShapeKind::kPlane, Rigid{R, Vec3{0, 0, h}}, 0, 0, 0, tex);
  } else if (type == "wall") {
    if (!n["size"]) rd.fail(n, what + " needs 'size' ([width, height] in m)");
    auto sz = rd.numbers(n["size"], 2, what + ".size");
    if (sz[0] <= 0 || sz[1] <= 0) rd.fail(n["size"], what + ".size must be positive");
    tdef.kind = "noise";
    tdef.color = {196, 192, 184};
    tdef.contrast = 0.15f;
    int tex = b.texture(b.texture_spec(n["texture"], what + ".texture", tdef), 2.0f);
    // rectangle frame: z = the wall's +y (its front, where textures read left to right), y = up,
    // x = y cross z = the wall's -x (to the right as seen from the front)
    Rigid local{Mat3::from_cols({-1, 0, 0}, {0, 0, 1}, {0, 1, 0}), Vec3{0, 0, sz[1] / 2}};
    b.shape(oi, ShapeKind::kRect, T * local, sz[0] / 2, sz[1] / 2, 0, tex);
  } else if (type == "box") {
    if (!n["size"]) rd.fail(n, what + " needs 'size' ([x, y, z] in m)");
    Vec3 sz = rd.vec3(n["size"], what + ".size");
    if (sz.x <= 0 || sz.y <= 0 || sz.z <= 0) rd.fail(n["size"], what + ".size must be positive");
    tdef.kind = "noise";
    tdef.color = {150, 120, 90};
    int tex = b.texture(b.texture_spec(n["texture"], what + ".texture", tdef), 1.0f);
    b.shape(oi, ShapeKind::kBox, T * Rigid{Mat3{}, Vec3{0, 0, sz.z / 2}}, sz.x / 2, sz.y / 2,
            sz.z / 2, tex);
  } else if (type == "cylinder") {
    double r0 = rd.positive(n, "radius", 0, what);
    double r1 = rd.number(n, "radius_top", r0, what, 0, 1e3);
    double h = rd.positive(n, "height", 0, what);
    tdef.kind = "rich";
    TextureSpec ts = b.texture_spec(n["texture"], what + ".texture", tdef);
    // by default the texture wraps exactly once around (no seam)
    int tex = b.texture(ts, static_cast<float>(2 * kPi * (r0 + r1) / 2));
    b.shape(oi, ShapeKind::kCone, T, r0, r1, h, tex);
  } else if (type == "person") {
    double H = rd.number(n, "height", 1.75, what, 0.5, 2.5);
    double s = H / 1.75;
    TextureSpec shirt = tdef;
    shirt.kind = "shirt";
    shirt.color = {60, 100, 160};
    TextureSpec trousers = tdef;
    trousers.kind = "trousers";
    trousers.color = {40, 55, 90};
    trousers.seed ^= 0x1234;
    TextureSpec skin = tdef;
    skin.kind = "skin";
    skin.color = {224, 180, 150};
    int t_shirt = b.texture(b.texture_spec(n["texture"], what + ".texture", shirt),
                            static_cast<float>(0.9 * s));
    int t_trousers = b.texture(b.texture_spec(n["trousers"], what + ".trousers", trousers),
                               static_cast<float>(0.5 * s));
    double head_r = 0.11 * s;
    int t_skin = b.texture(b.texture_spec(n["skin"], what + ".skin", skin),
                           static_cast<float>(2 * kPi * head_r), static_cast<float>(2 * head_r));
    TextureSpec neck = skin;
    neck.kind = "flat";
    int t_neck = b.texture(neck, 1.0f);
    for (double side : {-1.0, 1.0}) {  // legs, arms
      b.beam(oi, T, {0, side * 0.1 * s, 0.08 * s}, {0, side * 0.1 * s, 0.86 * s}, 0.075 * s,
             t_trousers);
      b.beam(oi, T, {0, side * 0.26 * s, 1.40 * s}, {0.06 * s, side * 0.28 * s, 0.86 * s},
             0.055 * s, t_shirt);
    }
    b.shape(oi, ShapeKind::kBox, T * Rigid{Mat3{}, Vec3{0, 0, 1.16 * s}}, 0.11 * s, 0.2 * s,
            0.3 * s, t_shirt);
    TextureSpec dark = trousers;
    dark.kind = "noise";
    dark.color = {30, 26, 24};
    dark.contrast = 0.3f;
    int t_dark = b.texture(dark, 0.3f);
    b.shape(oi, ShapeKind::kBox, T * Rigid{Mat3{}, Vec3{0, 0, 0.86 * s}}, 0.115 * s, 0.205 * s,
            0.025 * s, t_dark);  // belt
    for (double side : {-1.0, 1.0}) {
      b.shape(oi, ShapeKind::kBox, T * Rigid{Mat3{}, Vec3{0.05 * s, side * 0.1 * s, 0.04 * s}},
              0.13 * s, 0.055 * s, 0.04 * s, t_dark);  // shoes
      b.shape(oi, ShapeKind::kCapsule,
              T * Rigid{Mat3{}, Vec3{0.07 * s, side * 0.285 * s, 0.78 * s}}, 0.045 * s, 0, 0.04 * s,
              t_neck);  // hands
    }
    b.shape(oi, ShapeKind::kCapsule, T * Rigid{Mat3{}, Vec3{0, 0, 1.44 * s}}, 0.05 * s, 0, 0.08 * s,
            t_neck);
    b.shape(oi, ShapeKind::kCapsule, T * Rigid{Mat3{}, Vec3{0, 0, 1.64 * s}}, head_r, 0, 0, t_skin);
  } else if (type == "frame") {
    Vec3 sz = n["size"] ? rd.vec3(n["size"], what + ".size") : Vec3{1.0, 1.0, 1.8};
    if (sz.x <= 0 || sz.y <= 0 || sz.z <= 0) rd.fail(n["size"], what + ".size must be positive");
    int levels = static_cast<int>(rd.number(n, "levels", 4, what, 1, 50));
    double r = rd.number(n, "beam_radius", 0.012, what, 0.001, 0.5);
    bool diagonals = rd.boolean(n, "diagonals", true, what);
    tdef.kind = "bare";
    tdef.color = {176, 136, 92};
    int tex = b.texture(b.texture_spec(n["texture"], what + ".texture", tdef), 0.5f);
    if (n["beams"]) {
      const YAML::Node bl = n["beams"];
      if (!bl.IsSequence() || bl.size() == 0)
        rd.fail(bl, what + ".beams must be a list of [x0, y0, z0, x1, y1, z1]");
      for (std::size_t i = 0; i < bl.size(); ++i) {
        auto v = rd.numbers(bl[i], 6, what + ".beams[" + std::to_string(i) + "]");
        b.beam(oi, T, {v[0], v[1], v[2]}, {v[3], v[4], v[5]}, r, tex);
      }
    } else {
      double hx = sz.x / 2, hy = sz.y / 2;
      const Vec3 corner[4] = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
      for (const auto& c : corner) b.beam(oi, T, c, c + Vec3{0, 0, sz.z}, r, tex);
      for (int k = 0; k <= levels; ++k) {
        double z = sz.z * k / levels;
        for (int i = 0; i < 4; ++i) {
          Vec3 a = corner[i] + Vec3{0, 0, z}, e = corner[(i + 1) % 4] + Vec3{0, 0, z};
          b.beam(oi, T, a, e, r, tex);
          if (diagonals && k < levels) {
            double z1 = sz.z * (k + 1) / levels;
            if ((k + i) % 2)
              b.beam(oi, T, a, corner[(i + 1) % 4] + Vec3{0, 0, z1}, r, tex);
            else
              b.beam(oi, T, e, corner[i] + Vec3{0, 0, z1}, r, tex);
          }
        }
      }
    }
  }
}

}  // namespace

Scene load_scene_text(const std::string& text, const std::string& origin, const std::string& folder,
                      SceneTextures textures, const std::vector<std::string>& photo_folders) {
  Reader rd(origin);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    rd.fail_mark(e.mark, "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap())
    rd.fail(root,
            "a scene file is a map with 'objects' (and optionally scene, duration, drone, light, "
            "sky, operator)");
  rd.keys(root, "the scene",
          {"scene", "description", "duration", "drone", "light", "sky", "objects", "operator"});

  Scene scene;
  scene.file = origin;
  scene.name = rd.string(root, "scene", std::filesystem::path(origin).stem().string(), "scene");
  scene.duration = rd.number(root, "duration", 0, "scene", 0, 1e9);
  if (YAML::Node d = root["drone"]) {
    rd.keys(d, "drone", {"position", "yaw_deg"});
    if (d["position"]) scene.start_position = rd.vec3(d["position"], "drone.position");
    scene.start_yaw = deg2rad(rd.number(d, "yaw_deg", 0, "drone", -360, 360));
  }
  if (YAML::Node l = root["light"]) {
    rd.keys(l, "light", {"direction", "ambient"});
    if (l["direction"]) {
      Vec3 dir = rd.vec3(l["direction"], "light.direction");
      if (norm(dir) < 1e-9) rd.fail(l["direction"], "light.direction must not be zero");
      scene.sun_direction = normalized(dir);
    }
    scene.ambient = rd.number(l, "ambient", scene.ambient, "light", 0, 1);
  }
  if (YAML::Node s = root["sky"]) {
    rd.keys(s, "sky", {"zenith", "horizon"});
    if (s["zenith"]) scene.sky_zenith = rd.color(s["zenith"], "sky.zenith");
    if (s["horizon"]) scene.sky_horizon = rd.color(s["horizon"], "sky.horizon");
  }
  YAML::Node objs = root["objects"];
  if (!objs) rd.fail(root, "the scene needs 'objects' (a list)");
  if (!objs.IsSequence()) rd.fail(objs, "'objects' must be a list");
  Builder b{rd, scene, folder, textures, photo_folders};
  std::set<std::string> names;
  for (std::size_t i = 0; i < objs.size(); ++i) parse_object(rd, b, objs[i], i, names);
  if (YAML::Node op = root["operator"]) parse_operator(rd, op, scene.op);

  // the drone must start clear of every object
  for (const auto& o : scene.objects) {
    if (!o.active(0)) continue;
    for (int si : o.shapes)
      if (Scene::distance(scene.shapes[static_cast<std::size_t>(si)], scene.start_position) <= 0) {
        YAML::Node d = root["drone"];
        rd.fail(d ? d : root, "the drone starts inside object '" + o.name + "'");
      }
  }
  return scene;
}

Scene load_scene_file(const std::string& path, const std::vector<std::string>& photo_folders,
                      SceneTextures textures) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot read the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_scene_text(ss.str(), path, std::filesystem::path(path).parent_path().string(),
                         textures, photo_folders);
}

}  // namespace dfg::sim
