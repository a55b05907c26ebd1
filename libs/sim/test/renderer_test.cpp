// The simulator's renderer on its own (no node, no executor): the depth it reports is the true
// z-depth of the scene's geometry, and the image shows the texture where the geometry is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "dfg_sim/frames.hpp"
#include "dfg_sim/renderer.hpp"
#include "dfg_sim/scene_loader.hpp"

using namespace dfg::sim;

namespace {

dfg::msg::CameraModel pinhole(int w, int h, double f) {
  dfg::msg::CameraModel c;
  c.width = w, c.height = h;
  c.fx = c.fy = f;
  c.cx = (w - 1) / 2.0, c.cy = (h - 1) / 2.0;
  return c;
}

// A textured wall 4 m in front of a camera at (0, 0, 1) in S looking along +x (Q's front), large
// enough (40 x 40 m, from z = -10 m) to fill the whole view.
std::shared_ptr<const Scene> wall_scene() {
  return std::make_shared<Scene>(load_scene_text(R"(
drone: {position: [0, 0, 1]}
objects:
  - {name: w, type: wall, position: [4, 0, -10], yaw_deg: 90, size: [40, 40],
     texture: {kind: checker, scale: 4}}
)",
                                                 "inline", ""));
}

float depth_at(const dfg::msg::Image& d, int u, int v) {
  float z;
  std::memcpy(&z, d.data.data() + static_cast<std::size_t>(v) * d.step + u * sizeof(float),
              sizeof z);
  return z;
}

}  // namespace

TEST(Renderer, DepthIsTheTrueDistanceAlongTheOpticalAxis) {
  auto scene = wall_scene();
  Renderer r(scene, pinhole(160, 90, 100.0), RenderSettings{dfg::msg::Image::Encoding::kGray8, 0});
  const Rigid T_SC{R_QC(), Vec3{0, 0, 1}};  // level camera looking along +x of S
  dfg::msg::Image img, depth;
  r.render(T_SC, 0.0, 1, img, &depth);
  ASSERT_EQ(depth.width, 160);
  ASSERT_EQ(depth.height, 90);
  ASSERT_EQ(depth.encoding, dfg::msg::Image::Encoding::kDepth32F);
  // a plane perpendicular to the optical axis: the same z-depth at every pixel
  for (int v = 0; v < 90; v += 11)
    for (int u = 0; u < 160; u += 13)
      EXPECT_NEAR(depth_at(depth, u, v), 4.0f, 1e-4f) << u << "," << v;
  // the checker (0.5 m cells, 12 px at 4 m): its two colours, not one flat grey level
  int lo = 255, hi = 0;
  for (auto p : img.data) lo = std::min<int>(lo, p), hi = std::max<int>(hi, p);
  EXPECT_GT(hi - lo, 20);
}

TEST(Renderer, NothingHitIsZeroDepthAndTheSeedOnlyChangesTheNoise) {
  auto scene = wall_scene();
  Renderer r(scene, pinhole(64, 36, 40.0), RenderSettings{dfg::msg::Image::Encoding::kGray8, 2.0});
  dfg::msg::Image a, b, depth;  // looking away from the wall (yawed by pi), at the sky
  r.render(Rigid{rot_z(kPi) * R_QC(), Vec3{0, 0, 1}}, 0.0, 1, a, &depth);
  int zero = 0;
  for (int v = 0; v < 36; ++v)
    for (int u = 0; u < 64; ++u) zero += depth_at(depth, u, v) == 0.0f;
  EXPECT_EQ(zero, 64 * 36) << "looking away from the only object, every pixel is sky";
  r.render(Rigid{rot_z(kPi) * R_QC(), Vec3{0, 0, 1}}, 0.0, 2, b, nullptr);
  ASSERT_EQ(a.data.size(), b.data.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) differ += a.data[i] != b.data[i];
  EXPECT_GT(differ, 0) << "a different noise seed gives different sensor noise";
}
