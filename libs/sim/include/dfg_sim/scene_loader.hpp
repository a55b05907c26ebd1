#pragma once
// Reads scene files (YAML) into a Scene, validating every field: each mistake is reported as
// `file:line:col: what is wrong and what was expected` (positions from yaml-cpp's Node::Mark()).
//
//   scene: pylons                      # name
//   duration: 40                       # s of simulated time (0 or absent: until stopped)
//   drone: {position: [0, 0, 1.0], yaw_deg: 0}
//   light: {direction: [0.4, 0.3, 1.0], ambient: 0.45}
//   sky: {zenith: [110, 150, 215], horizon: [205, 215, 228]}
//   objects:
//     - {name: ground, type: ground, texture: {kind: noise, color: [110, 118, 92], scale: 4}}
//     - {name: pylon_left, type: cylinder, position: [2, 0.45, 0], radius: 0.3, radius_top: 0.12,
//        height: 1.6, texture: {kind: rich}, appear_at: 0}
//   operator: {mode: assisted, rate_hz: 10, commands: [{t: 1.0, vx: 0.5}, {t: 11, hover: true}]}
//
// The frame is S: x, y horizontal, z up; an object's `position` is its foot point (the centre of
// its bottom; for a wall the middle of its bottom edge), `yaw_deg` / `rpy_deg` turn it.
#include <stdexcept>
#include <string>
#include <vector>

#include "dfg_sim/scene.hpp"

namespace dfg::sim {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What load_scene_text() and load_scene_file() build besides the checked geometry.
enum class SceneTextures {
  kBuild,  ///< synthesize every texture (what rendering needs)
  kSkip,   ///< check the file only: Scene::textures holds nullptr for each texture (the
           ///< synthesis costs about 0.1 s per object; the fuzzer checks files thousands of times)
  kOnDemand,  ///< read the photos now; leave the procedural textures to the renderer, which
              ///< builds each when a shape using it comes into view (TextureCache)
};

/// Parses scene text; `origin` names it in error messages, `folder` (then `photo_folders`, then
/// the working directory) resolves relative photo paths.
Scene load_scene_text(const std::string& text, const std::string& origin, const std::string& folder,
                      SceneTextures textures = SceneTextures::kBuild,
                      const std::vector<std::string>& photo_folders = {});

/// Reads and validates a scene file; throws SceneError. A relative photo texture file is looked
/// up in the scene file's folder, then in `photo_folders`, then in the working directory.
Scene load_scene_file(const std::string& path, const std::vector<std::string>& photo_folders = {},
                      SceneTextures textures = SceneTextures::kBuild);

/// The built-in default scene (graphs/scenes/pylons.yaml, embedded at build time).
const char* default_scene_text();

}  // namespace dfg::sim
