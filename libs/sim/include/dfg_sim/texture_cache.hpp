#pragma once
// The textures a renderer uses, made when a shape that needs one comes into view, and only the
// mip levels that its distance needs kept. A scene loaded with SceneTextures::kOnDemand holds
// the specs of its procedural textures only (about 5.6 MB each once built: a 1024 x 1024 RGBA
// page and its mip chain, 0.1 s to synthesize); a long track of printed posts would otherwise
// hold hundreds at once, most of them far ahead, where a post covers a few pixels and the
// renderer reads a level of 16 x 16 texels. Building one depends on its spec alone (its seed
// included), so a texture built again after it was dropped is the same, texel for texel, and so
// is every frame.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "dfg_sim/scene.hpp"

namespace dfg::sim {

class TextureCache {
 public:
  /// Keeps at most `capacity` built textures beyond those of the current frame (0: no limit).
  TextureCache(std::shared_ptr<const Scene> scene, std::size_t capacity);

  /// The texture with Scene index `index` for frame `frame`, holding every mip level a pixel
  /// footprint (m on the surface) of at least `min_footprint` reads: the scene's own when it
  /// holds one, else built from Scene::texture_specs (again, when the levels kept are too
  /// coarse) and kept.
  const Texture* get(int index, std::uint64_t frame, float min_footprint = 0.0f);
  /// After a frame's get() calls (the pointers they gave stay valid until the next trim()):
  /// drops textures not used in `frame`, least recently used first,
  /// while more than `capacity` are kept, and in those used, the levels finer than two below the
  /// finest the frame needed (the margin saves rebuilding at every step of an approach).
  void trim(std::uint64_t frame);
  /// Bytes of texels the built textures hold.
  std::size_t bytes() const;

  std::size_t kept() const { return kept_; }
  std::int64_t built() const { return built_; }

 private:
  struct Entry {
    std::shared_ptr<Texture> texture;
    std::uint64_t last_frame = 0;
    int need = 0;  // the finest level asked for in last_frame
  };
  std::shared_ptr<const Scene> scene_;
  std::size_t capacity_;
  std::vector<Entry> entries_;                     // per scene texture index
  std::vector<std::shared_ptr<Texture>> retired_;  // rebuilt during the frame, freed by trim()
  std::size_t kept_ = 0;
  std::int64_t built_ = 0;
};

}  // namespace dfg::sim
