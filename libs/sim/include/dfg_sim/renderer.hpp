#pragma once
// Ray-casting renderer of a Scene for a pinhole + radial-tangential camera.
//
// Once, at construction: one unit ray per pixel (the distortion inverted by Newton's method) and
// one bounding cone per 16x16 tile. Per frame: each active shape's transform into the camera
// (so a pixel costs one 3x3 product and one analytic intersection per candidate shape), the
// shapes whose bounding spheres meet each tile's cone, then per pixel the nearest hit, its
// texture (mip level by footprint, bilinear), Lambert shading with ambient light, a sky gradient
// where nothing is hit, and Gaussian-like sensor noise (seeded). No allocation per pixel.
//
// The pixel pass may run on several threads (RenderSettings::threads), tile by tile, and gives
// the same bytes as one thread: the noise is one xorshift sequence over the pixels in tile
// order, and each tile's place in it is reached by a jump matrix (xorshift is linear over
// GF(2), so n steps are one 32x32 bit matrix), computed once per tile at construction.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "dfg_msg/image.hpp"
#include "dfg_sim/camera_model.hpp"
#include "dfg_sim/scene.hpp"
#include "dfg_sim/texture_cache.hpp"

namespace dfg::sim {

struct RenderSettings {
  msg::Image::Encoding encoding = msg::Image::Encoding::kBgr8;  ///< kGray8 or kBgr8
  double noise_std = 2.0;  ///< sensor noise, in 8-bit grey levels
  /// On-demand textures (SceneTextures::kOnDemand) kept built beyond those in view (0: all)
  std::size_t kept_textures = 16;
  /// Threads for the pixel pass: 1 renders on the caller's thread, 0 one per core (at most 8).
  /// The image is the same for any number.
  int threads = 1;
};

class Renderer {
 public:
  Renderer(std::shared_ptr<const Scene> scene, const msg::CameraModel& camera,
           RenderSettings settings = {});

  /// Renders the view of a camera at pose T_SC (camera in S) at scene time t (s). `depth` (may be
  /// null) receives the z-depth (m along the optical axis, 0 where nothing is hit) as kDepth32F.
  /// Fills data, width, height, step, encoding and camera; stamps are the caller's.
  void render(const Rigid& T_SC, double t, std::uint64_t noise_seed, msg::Image& image,
              msg::Image* depth);

  const CameraModel& camera() const { return cam_; }
  /// The textures built on demand (a scene loaded with SceneTextures::kOnDemand).
  const TextureCache& textures() const { return textures_; }
  /// Threads the pixel pass uses (RenderSettings::threads resolved).
  int threads() const { return threads_; }

 private:
  struct Tile {
    int x0, y0, x1, y1;
    Vec3f axis;
    float cos_t, sin_t;
    bool any;
  };
  /// A 32x32 matrix over GF(2) by its columns: x -> XOR of col[j] over the bits j set in x.
  struct BitMatrix {
    std::uint32_t col[32];
    std::uint32_t apply(std::uint32_t x) const;
  };
  struct FrameShape {
    ShapeKind kind;
    Mat3f M;      // camera -> local
    Vec3f o;      // camera centre in local
    Vec3f light;  // towards the light, local
    float a, b, c, k;
    const Texture* tex;  // resolved once the shape is known to be in view (binning)
    int tex_index;       // Scene texture index, -1: none
    float tex_r;         // radius for (angle -> metres) on cones and capsules
    bool plane_above;
    Vec3f bound_c;  // bounding sphere centre in C (rel. to the camera centre)
    float bound_r;
    float near;  // lower bound of the distance to any point of the shape
    bool infinite;
  };

  std::shared_ptr<const Scene> scene_;
  TextureCache textures_;
  std::uint64_t frame_ = 0;
  CameraModel cam_;
  RenderSettings settings_;
  int w_, h_;
  std::vector<float> rx_, ry_, rz_;
  std::vector<std::uint8_t> valid_;
  std::vector<Tile> tiles_;
  std::vector<BitMatrix> noise_jump_;  ///< per tile: the noise draws of the tiles before it
  int threads_ = 1;
  float pixel_angle_;
  // per-frame scratch, reused
  std::vector<FrameShape> fs_;
  std::vector<std::uint16_t> cand_;
  std::vector<int> cand_begin_;

  struct PixelPass;
  void render_tile(const PixelPass& pass, std::size_t ti, std::uint32_t& rs) const;
};

}  // namespace dfg::sim
