// The simulator's renderer on its own (no node, no executor): the depth it reports is the true
// z-depth of the scene's geometry, and the image shows the texture where the geometry is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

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

// A scene file's text: `n` textured posts (r 0.3 m, 2.5 m high) along x from `first_x`, every
// `spacing` m, alternately 1 m to the left and to the right; the drone at 1.2 m.
std::string posts_text(int n, int first_x, int spacing) {
  std::string text = "drone: {position: [0, 0, 1.2]}\nobjects:\n";
  for (int k = 0; k < n; ++k)
    text += "  - {name: post_" + std::to_string(k) + ", type: cylinder, position: [" +
            std::to_string(first_x + spacing * k) + ", " + (k % 2 ? "-1" : "1") +
            ", 0], radius: 0.3, height: 2.5, texture: {kind: rich}}\n";
  return text;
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

// Textures on demand (SceneTextures::kOnDemand, TextureCache): a track of printed posts flown
// past renders the same pixels as with every texture built at load, while only the posts in
// view have a built texture, holding only the mip levels their distance needs; with room for one
// texture beyond a frame's, textures dropped behind the camera are built again when seen again
// (a flight back), and the frames are still the same.
TEST(Renderer, TexturesOnDemandGiveTheSameFramesAndKeepOnlyThoseInView) {
  const std::string text = posts_text(12, 4, 3);
  auto eager = std::make_shared<Scene>(load_scene_text(text, "posts", ""));
  auto lazy = std::make_shared<Scene>(load_scene_text(text, "posts", "", SceneTextures::kOnDemand));
  ASSERT_EQ(lazy->textures.size(), 12u);
  EXPECT_TRUE(std::all_of(lazy->textures.begin(), lazy->textures.end(),
                          [](const auto& t) { return t == nullptr; }));
  ASSERT_EQ(lazy->texture_specs.size(), 12u);
  RenderSettings rs{dfg::msg::Image::Encoding::kBgr8, 2.0};
  rs.kept_textures = 1;
  Renderer a(eager, pinhole(160, 90, 120.0), rs), b(lazy, pinhole(160, 90, 120.0), rs);
  int frames = 0;
  for (double x : {0.0, 9.0, 18.0, 27.0, 0.0}) {  // along the track, then back to the start
    const Rigid T_SC{R_QC(), Vec3{x, 0, 1.2}};
    dfg::msg::Image ia, ib;
    a.render(T_SC, 0.0, 7, ia, nullptr);
    b.render(T_SC, 0.0, 7, ib, nullptr);
    ASSERT_EQ(ia.data, ib.data) << "frame at x " << x;
    if (x == 27.0) {  // the 4 posts ahead (x 28..37) and one more
      EXPECT_LE(b.textures().kept(), 5u) << "the posts behind were dropped";
    }
    // a post 4 m or more ahead of this 120 px focal length needs no level finer than 32 texels
    // per metre: far less than the full pages the eager scene holds
    EXPECT_LT(b.textures().bytes() * 8, eager->textures.size() * eager->textures[0]->bytes())
        << "frame at x " << x;
    ++frames;
  }
  EXPECT_EQ(frames, 5);
  EXPECT_GT(b.textures().built(), 12) << "posts seen again were built again";
  EXPECT_EQ(a.textures().built(), 0) << "the eager scene's own textures";
}

// The pixel pass on several threads gives the same bytes as on one: image (noise included),
// depth, gray and BGR, with a camera whose strong distortion leaves pixels without a ray (no
// noise drawn for them), and for several frames and seeds in a row.
TEST(Renderer, AnyNumberOfThreadsRendersTheSameFrame) {
  const std::string text = posts_text(6, 3, 2);
  auto scene = std::make_shared<Scene>(load_scene_text(text, "posts", ""));
  dfg::msg::CameraModel cam = pinhole(200, 120, 90.0);
  cam.k1 = -0.45;  // folds over near the corners: those rays are invalid
  cam.p1 = 0.001;
  for (auto enc : {dfg::msg::Image::Encoding::kBgr8, dfg::msg::Image::Encoding::kGray8}) {
    RenderSettings one{enc, 2.0};
    one.threads = 1;
    Renderer serial(scene, cam, one);
    ASSERT_EQ(serial.threads(), 1);
    for (int n : {2, 3, 8, 0}) {
      RenderSettings many = one;
      many.threads = n;
      Renderer parallel(scene, cam, many);
      if (n > 0) {
        EXPECT_EQ(parallel.threads(), n);
      }
      EXPECT_GE(parallel.threads(), 1);
      for (int f = 0; f < 3; ++f) {
        const Rigid T_SC{R_QC(), Vec3{0.4 * f, 0.1 * f, 1.2}};
        dfg::msg::Image a, b, da, db;
        serial.render(T_SC, 0.0, 1000 + f, a, &da);
        parallel.render(T_SC, 0.0, 1000 + f, b, &db);
        ASSERT_EQ(a.data, b.data) << n << " threads, frame " << f;
        ASSERT_EQ(da.data, db.data) << n << " threads, frame " << f;
        EXPECT_GT(std::count_if(a.data.begin(), a.data.end(), [](auto v) { return v != 0; }), 0)
            << "something was drawn";
      }
    }
  }
  // without noise as well (no jump tables then)
  RenderSettings quiet{dfg::msg::Image::Encoding::kBgr8, 0.0};
  RenderSettings quiet2 = quiet;
  quiet2.threads = 2;
  Renderer q1(scene, cam, quiet), q2(scene, cam, quiet2);
  dfg::msg::Image a, b;
  q1.render(Rigid{R_QC(), Vec3{0, 0, 1.2}}, 0.0, 5, a, nullptr);
  q2.render(Rigid{R_QC(), Vec3{0, 0, 1.2}}, 0.0, 5, b, nullptr);
  EXPECT_EQ(a.data, b.data);
}

TEST(TextureCache, BuildsOnceKeepsWhatIsInViewAndDropsTheLeastRecentlyUsed) {
  std::string text = "objects:\n";
  for (int k = 0; k < 4; ++k)
    text += "  - {name: p" + std::to_string(k) + ", type: cylinder, position: [" +
            std::to_string(4 + k) + ", 0, 0], radius: 0.3, height: 2, texture: {kind: noise}}\n";
  auto scene = std::make_shared<Scene>(load_scene_text(text, "p", "", SceneTextures::kOnDemand));
  TextureCache c(scene, 2);
  const Texture* t0 = c.get(0, 1);
  ASSERT_NE(t0, nullptr);
  EXPECT_EQ(c.get(0, 1), t0) << "built once";
  c.trim(1);
  c.get(1, 2);
  c.trim(2);
  c.get(2, 3);
  c.trim(3);
  EXPECT_EQ(c.kept(), 2u) << "texture 0, unused since frame 1, dropped";
  EXPECT_EQ(c.built(), 3);
  // one frame that needs more than the capacity keeps them all
  for (int k = 0; k < 4; ++k) c.get(k, 4);
  c.trim(4);
  EXPECT_EQ(c.kept(), 4u);
  EXPECT_EQ(c.built(), 5);  // 0 and 3 built (again)
  c.get(3, 5);
  c.trim(5);
  EXPECT_EQ(c.kept(), 2u) << "3 (in frame 5) and the most recent other one";
  EXPECT_THROW(c.get(4, 6), std::out_of_range);
  // one texture on a far shape and a near one in the same frame: the near one needs finer levels,
  // the texture is built again, and the far shape's pointer stays valid until trim()
  const Texture* far = c.get(1, 7, 10.0f);
  const Texture* near = c.get(1, 7, 0.0f);
  EXPECT_NE(far, near);
  EXPECT_EQ(near->first_level(), 0);
  const Rgb px =
      far->sample(0.25f, 0.5f, 10.0f);  // read after the rebuild (ASan: no use after free)
  EXPECT_EQ(px.r, near->sample(0.25f, 0.5f, 10.0f).r);
  // and a far shape after the near one keeps the near one's levels
  EXPECT_EQ(c.get(1, 7, 10.0f), near);
  EXPECT_EQ(near->first_level(), 0) << "the near shape still reads level 0 in this frame";
  c.trim(7);
  // a scene loaded with every texture built: the cache hands out the scene's own
  auto built = std::make_shared<Scene>(load_scene_text(text, "p", ""));
  TextureCache own(built, 2);
  EXPECT_EQ(own.get(1, 1), built->textures[1].get());
  EXPECT_EQ(own.built(), 0);
}
