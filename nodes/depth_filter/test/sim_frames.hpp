#pragma once
// Frames for the depth filter's tests and benchmark: the simulator's ray caster renders a scene
// from a camera pose (grey, with sensor noise) together with its true z-depth.
#include <cstring>
#include <memory>
#include <string>

#include "dfg_msg/vision.hpp"
#include "dfg_sim/frames.hpp"
#include "dfg_sim/renderer.hpp"
#include "dfg_sim/scene_loader.hpp"

namespace dfg::depth_filter::testing {

/// The simulated AR.Drone's front camera without its lens distortion (640x360, fx 565).
inline msg::CameraModel sim_camera() {
  msg::CameraModel c;
  c.width = 640, c.height = 360;
  c.fx = c.fy = 565.0;
  c.cx = 319.5, c.cy = 179.5;
  return c;
}

/// A camera at position p (S) looking along +x of S, yawed by `yaw` (rad).
inline sim::Rigid camera_at(const sim::Vec3& p, double yaw = 0) {
  return sim::Rigid{sim::rot_z(yaw) * sim::R_QC(), p};
}

struct Rendered {
  msg::KeyImage frame;  ///< image and pose (W = S here)
  msg::Image depth;     ///< true z-depth (kDepth32F, 0 where nothing is hit)
  float depth_at(int u, int v) const {
    float z;
    std::memcpy(&z,
                depth.data.data() + static_cast<std::size_t>(v) * depth.step + u * sizeof(float),
                sizeof z);
    return z;
  }
};

class SimCamera {
 public:
  explicit SimCamera(const std::string& scene_text, double noise_std = 2.0)
      : scene_(std::make_shared<sim::Scene>(sim::load_scene_text(scene_text, "inline", ""))),
        renderer_(scene_, sim_camera(),
                  sim::RenderSettings{msg::Image::Encoding::kGray8, noise_std}) {}
  /// `t`: the scene's time (s), for objects that appear (`appear_at`).
  Rendered render(const sim::Rigid& T_SC, Nanos stamp, std::uint64_t seed, double t = 0.0) {
    Rendered r;
    renderer_.render(T_SC, t, seed, r.frame.image, &r.depth);
    r.frame.stamp = r.frame.image.stamp = stamp;
    r.frame.index = seed;
    r.frame.pose.stamp = stamp;
    r.frame.pose.T = sim::to_msg(T_SC);
    return r;
  }

 private:
  std::shared_ptr<const sim::Scene> scene_;
  sim::Renderer renderer_;
};

/// The main graph's scene (thesis 6.5): two newspaper pylons 2 m ahead in a room with print on
/// its walls.
inline std::string pylons_scene() { return sim::default_scene_text(); }

}  // namespace dfg::depth_filter::testing
