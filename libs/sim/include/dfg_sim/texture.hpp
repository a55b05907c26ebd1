#pragma once
// Textures of the simulated scene: RGB images with a mip chain, addressed in metres on the
// surface (u, v), repeated, filtered bilinearly within the mip level that matches the footprint
// of a pixel. Generators give a controlled amount of detail (thesis table 6.4): rich print-like
// pages, weak flat colour with a few large letters, clothing for the person, bare wood for thin
// beams, plus flat, checker, marker (tests) and value noise (ground, walls). A photograph can be
// loaded at run time (e.g. the TUM RGB-D keyframes in ../shared/data), with a procedural fallback.
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>
#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

namespace dfg::sim {

struct Rgb {
  float r = 0, g = 0, b = 0;
};

/// An 8-bit RGB image being drawn (the generators' canvas); drawing wraps around the edges so a
/// texture tiles without seams.
struct Canvas {
  int w = 0, h = 0;
  std::vector<float> px;  ///< w*h*3, 0..255
  Canvas(int w_, int h_, Rgb fill);
  void put(int x, int y, Rgb c, float alpha = 1.0f);
  void rect(int x0, int y0, int x1, int y1, Rgb c, float alpha = 1.0f);
  void ellipse(float cx, float cy, float rx, float ry, Rgb c, float alpha = 1.0f);
  /// A 5x7 glyph of A-Z / 0-9 with its top-left corner at (x, y), each dot `scale` pixels.
  void glyph(char ch, int x, int y, int scale, Rgb c);
  /// Width in pixels of `text` at `scale` (6 dots per character).
  static int text_width(const std::string& text, int scale) {
    return static_cast<int>(text.size()) * 6 * scale;
  }
  void text(const std::string& s, int x, int y, int scale, Rgb c);
};

class Texture {
 public:
  /// From an RGB canvas whose sides are powers of two; one repetition covers size_u x size_v m.
  Texture(const Canvas& c, float size_u, float size_v);

  /// Colour (0..255) at surface coordinates (u, v) in metres; `footprint` is the size of a pixel
  /// on the surface in metres (chooses the mip level). Inline: the renderer calls it per pixel.
  inline __attribute__((always_inline)) Rgb sample(float u, float v, float footprint) const;
  /// The mip level sample() reads for `footprint`; it never decreases as the footprint grows.
  inline __attribute__((always_inline)) int level_for(float footprint) const;

  /// Frees the levels finer than `level`: a shape that is far away needs none of them (the
  /// renderer's TextureCache drops them and builds the texture again when the shape comes near).
  /// sample() must then not be given a footprint whose level_for() is below first_level().
  void drop_levels_below(int level);
  int first_level() const { return first_level_; }
  /// Bytes of texels held (the levels not dropped).
  std::size_t bytes() const;

  int width() const { return levels_[0].w; }
  int height() const { return levels_[0].h; }
  float size_u() const { return size_u_; }
  float size_v() const { return size_v_; }
  /// Mean luminance and its standard deviation over the full-resolution texels (how much
  /// detail a texture has; tests and the README use it); 0 and 0 once level 0 was dropped.
  void stats(double& mean, double& stddev) const;

 private:
  struct Level {
    int w = 0, h = 0;
    float texels_per_m_u = 0, texels_per_m_v = 0;
    std::vector<std::uint32_t> rgba;
  };
  std::vector<Level> levels_;
  int first_level_ = 0;
  float size_u_, size_v_;
  float texels_per_m_u_, texels_per_m_v_;
};

/// What a scene file's `texture:` asks for.
struct TextureSpec {
  std::string kind =
      "flat";  ///< flat checker marker rich weak bare noise photo shirt trousers skin
  Rgb color{200, 200, 200};
  Rgb color2{20, 20, 20};
  float scale = 1.0f;      ///< metres covered by one repetition along u
  float scale_v = 0.0f;    ///< metres along v (0: as scale; photos: from their aspect)
  std::string text;        ///< weak: the large letters
  std::string file;        ///< photo: image file (resolved by the loader)
  float contrast = 0.35f;  ///< noise: relative amplitude
  int cells = 8;           ///< checker: cells per repetition
  float radius = 0.1f;     ///< marker: disc radius as a fraction of the repetition
  std::uint64_t seed = 1;
};

/// Builds a texture; `warning` receives a note when a photo could not be loaded (the procedural
/// rich texture is used instead).
std::shared_ptr<const Texture> make_texture(const TextureSpec& spec, std::string& warning);

namespace texture_detail {
inline int floor_int(float x) {
  int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}
}  // namespace texture_detail

inline __attribute__((always_inline)) int Texture::level_for(float footprint) const {
  // mip level: log2 of texels per pixel, rounded, from the float's exponent (no log call)
  float texels = footprint * texels_per_m_u_;
  int level = 0;
  if (texels > 1.0f) {
    std::uint32_t bits;
    std::memcpy(&bits, &texels, 4);
    level = static_cast<int>((bits >> 23) & 0xff) - 127 + ((bits & 0x7fffff) > 0x3504f3 ? 1 : 0);
    if (level >= static_cast<int>(levels_.size())) level = static_cast<int>(levels_.size()) - 1;
  }
  return level;
}

inline __attribute__((always_inline)) Rgb Texture::sample(float u, float v, float footprint) const {
  const Level& L = levels_[static_cast<std::size_t>(level_for(footprint))];
  const float s = u * L.texels_per_m_u - 0.5f, t = v * L.texels_per_m_v - 0.5f;
  const int xi = texture_detail::floor_int(s), yi = texture_detail::floor_int(t);
  const float ax = s - static_cast<float>(xi), ay = t - static_cast<float>(yi);
  const int mx = L.w - 1, my = L.h - 1;
  const int x0 = xi & mx, y0 = yi & my, x1 = (xi + 1) & mx, y1 = (yi + 1) & my;
  const std::uint32_t* row0 = &L.rgba[static_cast<std::size_t>(y0) * static_cast<std::size_t>(L.w)];
  const std::uint32_t* row1 = &L.rgba[static_cast<std::size_t>(y1) * static_cast<std::size_t>(L.w)];
  const std::uint32_t a = row0[x0], b = row0[x1], c = row1[x0], d = row1[x1];
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
#if defined(__SSE4_1__)
  auto texel = [](std::uint32_t p) {
    return _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(static_cast<int>(p))));
  };
  __m128 acc = _mm_mul_ps(texel(a), _mm_set1_ps(w00));
  acc = _mm_add_ps(acc, _mm_mul_ps(texel(b), _mm_set1_ps(w01)));
  acc = _mm_add_ps(acc, _mm_mul_ps(texel(c), _mm_set1_ps(w10)));
  acc = _mm_add_ps(acc, _mm_mul_ps(texel(d), _mm_set1_ps(w11)));
  alignas(16) float out[4];
  _mm_store_ps(out, acc);
  return {out[0], out[1], out[2]};
#else
  auto ch = [&](int sh) {
    return w00 * static_cast<float>((a >> sh) & 0xff) + w01 * static_cast<float>((b >> sh) & 0xff) +
           w10 * static_cast<float>((c >> sh) & 0xff) + w11 * static_cast<float>((d >> sh) & 0xff);
  };
  return {ch(0), ch(8), ch(16)};
#endif
}

}  // namespace dfg::sim
