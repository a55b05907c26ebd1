#include "dfg_sim/texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "dfg_sim/rng.hpp"

namespace dfg::sim {

namespace {

// 5x7 glyphs, one byte per row, bit 4 = leftmost dot.
struct Glyph {
  char c;
  std::uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {'A', {14, 17, 17, 31, 17, 17, 17}}, {'B', {30, 17, 17, 30, 17, 17, 30}},
    {'C', {14, 17, 16, 16, 16, 17, 14}}, {'D', {30, 17, 17, 17, 17, 17, 30}},
    {'E', {31, 16, 16, 30, 16, 16, 31}}, {'F', {31, 16, 16, 30, 16, 16, 16}},
    {'G', {14, 17, 16, 23, 17, 17, 15}}, {'H', {17, 17, 17, 31, 17, 17, 17}},
    {'I', {14, 4, 4, 4, 4, 4, 14}},      {'J', {7, 2, 2, 2, 2, 18, 12}},
    {'K', {17, 18, 20, 24, 20, 18, 17}}, {'L', {16, 16, 16, 16, 16, 16, 31}},
    {'M', {17, 27, 21, 21, 17, 17, 17}}, {'N', {17, 17, 25, 21, 19, 17, 17}},
    {'O', {14, 17, 17, 17, 17, 17, 14}}, {'P', {30, 17, 17, 30, 16, 16, 16}},
    {'Q', {14, 17, 17, 17, 21, 18, 13}}, {'R', {30, 17, 17, 30, 20, 18, 17}},
    {'S', {15, 16, 16, 14, 1, 1, 30}},   {'T', {31, 4, 4, 4, 4, 4, 4}},
    {'U', {17, 17, 17, 17, 17, 17, 14}}, {'V', {17, 17, 17, 17, 17, 10, 4}},
    {'W', {17, 17, 17, 21, 21, 21, 10}}, {'X', {17, 17, 10, 4, 10, 17, 17}},
    {'Y', {17, 17, 17, 10, 4, 4, 4}},    {'Z', {31, 1, 2, 4, 8, 16, 31}},
    {'0', {14, 17, 19, 21, 25, 17, 14}}, {'1', {4, 12, 4, 4, 4, 4, 14}},
    {'2', {14, 17, 1, 2, 4, 8, 31}},     {'3', {31, 2, 4, 2, 1, 17, 14}},
    {'4', {2, 6, 10, 18, 31, 2, 2}},     {'5', {31, 16, 30, 1, 1, 17, 14}},
    {'6', {6, 8, 16, 30, 17, 17, 14}},   {'7', {31, 1, 2, 4, 8, 8, 8}},
    {'8', {14, 17, 17, 14, 17, 17, 14}}, {'9', {14, 17, 17, 15, 1, 2, 12}},
};

const Glyph* find_glyph(char ch) {
  if (ch >= 'a' && ch <= 'z') ch = static_cast<char>(ch - 'a' + 'A');
  for (const auto& g : kFont)
    if (g.c == ch) return &g;
  return nullptr;
}

bool is_pow2(int v) { return v > 0 && (v & (v - 1)) == 0; }

std::uint32_t pack(float r, float g, float b) {
  auto q = [](float v) { return static_cast<std::uint32_t>(std::clamp(v, 0.0f, 255.0f) + 0.5f); };
  return q(r) | (q(g) << 8) | (q(b) << 16);
}

Rgb mix(Rgb a, Rgb b, float t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}
Rgb scaled(Rgb a, float s) { return {a.r * s, a.g * s, a.b * s}; }

// Near-Gaussian noise of standard deviation `amplitude`: the sum of four 16-bit uniforms per draw
// (Irwin-Hall), much cheaper than Box-Muller for a million texels.
void add_noise(Canvas& c, Rng& rng, float amplitude) {
  const float k = amplitude / (65536.0f * std::sqrt(4.0f / 12.0f));
  for (auto& v : c.px) {
    std::uint64_t r = rng.next();
    float s =
        static_cast<float>((r & 0xffff) + ((r >> 16) & 0xffff) + ((r >> 32) & 0xffff) + (r >> 48)) -
        2.0f * 65535.0f;
    v = std::clamp(v + s * k, 0.0f, 255.0f);
  }
}

// Tileable value noise in [0, 1): `octaves` octaves, the first with `cells` cells per side.
std::vector<float> value_noise(int w, int h, int cells, int octaves, Rng& rng) {
  std::vector<float> out(static_cast<std::size_t>(w) * h, 0.0f);
  float amp = 1.0f, total = 0.0f;
  for (int o = 0; o < octaves; ++o, cells *= 2, amp *= 0.55f) {
    int n = std::max(1, cells);
    std::vector<float> grid(static_cast<std::size_t>(n) * n);
    for (auto& g : grid) g = static_cast<float>(rng.uniform());
    for (int y = 0; y < h; ++y) {
      float gy = static_cast<float>(y) * n / h;
      int y0 = static_cast<int>(gy);
      float fy = gy - y0;
      fy = fy * fy * (3 - 2 * fy);
      int y1 = (y0 + 1) % n;
      y0 %= n;
      for (int x = 0; x < w; ++x) {
        float gx = static_cast<float>(x) * n / w;
        int x0 = static_cast<int>(gx);
        float fx = gx - x0;
        fx = fx * fx * (3 - 2 * fx);
        int x1 = (x0 + 1) % n;
        x0 %= n;
        float a = grid[static_cast<std::size_t>(y0) * n + x0],
              b = grid[static_cast<std::size_t>(y0) * n + x1];
        float c = grid[static_cast<std::size_t>(y1) * n + x0],
              d = grid[static_cast<std::size_t>(y1) * n + x1];
        float v = (a + (b - a) * fx) * (1 - fy) + (c + (d - c) * fx) * fy;
        out[static_cast<std::size_t>(y) * w + x] += amp * v;
      }
    }
    total += amp;
  }
  for (auto& v : out) v /= total;
  return out;
}

// --- generators -------------------------------------------------------------------------------

// A photo-like block: a gradient background with overlapping shapes of many sizes.
void photo_block(Canvas& c, Rng& rng, int x0, int y0, int x1, int y1) {
  Rgb a{static_cast<float>(rng.uniform(40, 200)), static_cast<float>(rng.uniform(40, 200)),
        static_cast<float>(rng.uniform(40, 200))};
  Rgb b{static_cast<float>(rng.uniform(20, 230)), static_cast<float>(rng.uniform(20, 230)),
        static_cast<float>(rng.uniform(20, 230))};
  for (int y = y0; y < y1; ++y)
    c.rect(x0, y, x1, y + 1, mix(a, b, static_cast<float>(y - y0) / std::max(1, y1 - y0)));
  int shapes = 6 + static_cast<int>((x1 - x0) * (y1 - y0) / 2500);
  for (int i = 0; i < shapes; ++i) {
    float rx = static_cast<float>(rng.uniform(3, std::max(4.0, (x1 - x0) * 0.25)));
    float ry = static_cast<float>(rng.uniform(3, std::max(4.0, (y1 - y0) * 0.25)));
    float cx = static_cast<float>(rng.uniform(x0 + rx, std::max<double>(x0 + rx + 1, x1 - rx)));
    float cy = static_cast<float>(rng.uniform(y0 + ry, std::max<double>(y0 + ry + 1, y1 - ry)));
    float g = static_cast<float>(rng.uniform(0, 255));
    Rgb col{g, static_cast<float>(std::clamp(g + rng.uniform(-60, 60), 0.0, 255.0)),
            static_cast<float>(std::clamp(g + rng.uniform(-60, 60), 0.0, 255.0))};
    if (rng.uniform() < 0.5)
      c.ellipse(cx, cy, rx, ry, col, 0.85f);
    else
      c.rect(static_cast<int>(cx - rx), static_cast<int>(cy - ry), static_cast<int>(cx + rx),
             static_cast<int>(cy + ry), col, 0.85f);
  }
}

char random_letter(Rng& rng) {
  static const char kLetters[] = "EEEETTTAAOOIINNSSHRRDLUCMWFGYPBVKXJQZ0123456789";
  return kLetters[rng.uniform_int(0, static_cast<int>(sizeof(kLetters)) - 2)];
}

// Newspaper-like page: columns of text lines (small glyphs), bold headlines, photos.
Canvas rich_page(int n, Rng& rng) {
  Canvas c(n, n, {236, 233, 222});
  const Rgb ink{28, 26, 30};
  const int columns = 4, gutter = n / 64;
  const int col_w = (n - gutter * (columns + 1)) / columns;
  for (int col = 0; col < columns; ++col) {
    int x0 = gutter + col * (col_w + gutter), x1 = x0 + col_w;
    int y = gutter;
    while (y < n - gutter) {
      double r = rng.uniform();
      if (r < 0.18) {  // headline: 1-2 lines of large bold glyphs
        int scale = rng.uniform_int(3, 6);
        int lines = rng.uniform_int(1, 2);
        for (int l = 0; l < lines && y + 8 * scale < n; ++l) {
          int x = x0;
          while (x + 6 * scale <= x1) {
            int word = rng.uniform_int(3, 8);
            for (int k = 0; k < word && x + 6 * scale <= x1; ++k, x += 6 * scale)
              c.glyph(random_letter(rng), x, y, scale, ink);
            x += 4 * scale;
          }
          y += 9 * scale;
        }
        y += gutter / 2;
      } else if (r < 0.40) {  // photo
        int ph = rng.uniform_int(n / 12, n / 4);
        int y1 = std::min(n - gutter, y + ph);
        photo_block(c, rng, x0, y, x1, y1);
        y = y1 + gutter / 2;
      } else {  // paragraph of small text
        int scale = rng.uniform() < 0.6 ? 1 : 2;
        int lines = rng.uniform_int(4, 14);
        for (int l = 0; l < lines && y + 8 * scale < n - gutter; ++l) {
          int x = x0 + (l == 0 ? 3 * 6 * scale : 0);
          int end = (l == lines - 1) ? x0 + rng.uniform_int(col_w / 4, col_w) : x1;
          while (x + 6 * scale <= end) {
            int word = rng.uniform_int(1, 9);
            for (int k = 0; k < word && x + 6 * scale <= end; ++k, x += 6 * scale)
              c.glyph(random_letter(rng), x, y, scale, ink);
            x += 3 * scale;
          }
          y += 9 * scale;
        }
        y += 4;
      }
    }
    // column rule
    if (col + 1 < columns)
      c.rect(x1 + gutter / 2, gutter, x1 + gutter / 2 + 1, n - gutter, {90, 90, 90});
  }
  add_noise(c, rng, 3.0f);
  return c;
}

// Flat colour with a few large letters (the uncovered pylon of thesis figure 6.11b).
Canvas weak_page(int n, const TextureSpec& s, Rng& rng) {
  Canvas c(n, n, s.color);
  std::string text = s.text.empty() ? "AIR" : s.text;
  // letters about a fifth of the repetition high, centred, repeated once around
  int scale = std::max(1, n / (5 * 7));
  while (scale > 1 && Canvas::text_width(text, scale) > n * 9 / 10) --scale;
  int tw = Canvas::text_width(text, scale);
  c.text(text, (n - tw) / 2, (n - 7 * scale) / 2, scale, s.color2);
  add_noise(c, rng, 1.0f);
  return c;
}

Canvas noise_page(int n, const TextureSpec& s, Rng& rng) {
  Canvas c(n, n, s.color);
  auto v = value_noise(n, n, 4, 6, rng);
  for (int i = 0; i < n * n; ++i) {
    float f = 1.0f + s.contrast * 2.0f * (v[static_cast<std::size_t>(i)] - 0.5f);
    for (int k = 0; k < 3; ++k) c.px[static_cast<std::size_t>(i) * 3 + k] *= f;
  }
  add_noise(c, rng, 2.0f);
  return c;
}

Canvas checker_page(int n, const TextureSpec& s) {
  Canvas c(n, n, s.color);
  int cells = std::max(1, s.cells);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (((x * cells / n) + (y * cells / n)) % 2) c.put(x, y, s.color2);
  return c;
}

Canvas marker_page(int n, const TextureSpec& s) {
  Canvas c(n, n, s.color);
  float r = s.radius * n;
  c.ellipse(n * 0.5f, n * 0.5f, r, r, s.color2);
  return c;
}

// Bare wood: a flat brown with faint grain along v.
Canvas bare_page(int n, const TextureSpec& s, Rng& rng) {
  Canvas c(n, n, s.color);
  auto v = value_noise(n, n, 2, 3, rng);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      float grain = 0.03f * std::sin(static_cast<float>(x) * 0.35f +
                                     6.0f * v[static_cast<std::size_t>(y) * n + x]);
      for (int k = 0; k < 3; ++k)
        c.px[(static_cast<std::size_t>(y) * n + x) * 3 + k] *= 1.0f + grain;
    }
  add_noise(c, rng, 1.0f);
  return c;
}

// Clothing: a plaid shirt with folds, buttons, a pocket and a printed logo on the chest.
Canvas shirt_page(int n, const TextureSpec& s, Rng& rng) {
  Canvas c(n, n, s.color);
  Rgb dark = scaled(s.color, 0.35f), light = mix(s.color, {245, 245, 240}, 0.7f);
  int period = n / 12, band = period / 3;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      bool bx = (x % period) < band, by = (y % period) < band;
      if (bx && by)
        c.put(x, y, scaled(dark, 0.7f));
      else if (bx || by)
        c.put(x, y, dark, 0.7f);
      if ((x % period) == period / 2 || (y % period) == period / 2) c.put(x, y, light, 0.8f);
    }
  auto folds = value_noise(n, n, 3, 3, rng);
  for (int i = 0; i < n * n; ++i)
    for (int k = 0; k < 3; ++k)
      c.px[static_cast<std::size_t>(i) * 3 + k] *= 0.7f + 0.6f * folds[static_cast<std::size_t>(i)];
  // u = 0 is the front: buttons down the middle, a pocket, a print
  for (int b = 0; b < 6; ++b)
    c.ellipse(0, n * (0.12f + 0.14f * b), n / 70.0f, n / 70.0f, {235, 235, 225});
  c.rect(n / 12, n * 6 / 10, n / 12 + n / 10, n * 6 / 10 + n / 9, dark, 0.8f);
  c.rect(-n / 5, n / 4, -n / 20, n / 4 + n / 7, {240, 236, 220});
  c.text("RUN", -n / 5 + n / 60, n / 4 + n / 40, std::max(1, n / 120), {20, 20, 30});
  add_noise(c, rng, 3.0f);
  return c;
}

Canvas trousers_page(int n, const TextureSpec& s, Rng& rng) {
  Canvas c(n, n, s.color);
  auto v = value_noise(n, n, 4, 4, rng);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      float twill = ((x + y) % 4 < 2) ? 1.06f : 0.94f;
      float f = twill * (0.8f + 0.4f * v[static_cast<std::size_t>(y) * n + x]);
      for (int k = 0; k < 3; ++k) c.px[(static_cast<std::size_t>(y) * n + x) * 3 + k] *= f;
    }
  c.rect(0, n * 3 / 10, n, n * 3 / 10 + n / 100, scaled(s.color, 0.6f));  // seams
  add_noise(c, rng, 3.0f);
  return c;
}

// Head: skin with hair at the back and top, eyes, brows and a mouth at u = 0 (the face).
Canvas skin_page(int n, const TextureSpec& s, Rng& rng) {
  Canvas c(n, n, s.color);
  Rgb hair{45, 32, 25};
  // u runs around the head (0 = front, wraps), v upward: hair on the top 40% and around the back
  c.rect(0, static_cast<int>(n * 0.62), n, n, hair);
  c.rect(n / 4, 0, n * 3 / 4, n, hair);
  auto eye = [&](float u) {
    c.ellipse(u * n, n * 0.55f, n / 40.0f, n / 60.0f, {245, 245, 245});
    c.ellipse(u * n, n * 0.55f, n / 90.0f, n / 90.0f, {40, 30, 25});
    c.rect(static_cast<int>(u * n - n / 30), static_cast<int>(n * 0.59f),
           static_cast<int>(u * n + n / 30), static_cast<int>(n * 0.60f), hair);
  };
  eye(0.06f);
  eye(0.94f);
  c.ellipse(0, n * 0.35f, n / 25.0f, n / 120.0f, {150, 60, 60});
  c.ellipse(static_cast<float>(n), n * 0.35f, n / 25.0f, n / 120.0f, {150, 60, 60});
  add_noise(c, rng, 2.0f);
  return c;
}

}  // namespace

// --- Canvas ------------------------------------------------------------------------------------

Canvas::Canvas(int w_, int h_, Rgb fill) : w(w_), h(h_), px(static_cast<std::size_t>(w_) * h_ * 3) {
  for (std::size_t i = 0; i < px.size(); i += 3)
    px[i] = fill.r, px[i + 1] = fill.g, px[i + 2] = fill.b;
}

void Canvas::put(int x, int y, Rgb c, float alpha) {
  x = ((x % w) + w) % w;
  y = ((y % h) + h) % h;
  float* p = &px[(static_cast<std::size_t>(y) * w + x) * 3];
  p[0] += (c.r - p[0]) * alpha;
  p[1] += (c.g - p[1]) * alpha;
  p[2] += (c.b - p[2]) * alpha;
}

void Canvas::rect(int x0, int y0, int x1, int y1, Rgb c, float alpha) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) put(x, y, c, alpha);
}

void Canvas::ellipse(float cx, float cy, float rx, float ry, Rgb c, float alpha) {
  if (rx <= 0 || ry <= 0) return;
  for (int y = static_cast<int>(std::floor(cy - ry)); y <= static_cast<int>(std::ceil(cy + ry));
       ++y)
    for (int x = static_cast<int>(std::floor(cx - rx)); x <= static_cast<int>(std::ceil(cx + rx));
         ++x) {
      float dx = (static_cast<float>(x) + 0.5f - cx) / rx,
            dy = (static_cast<float>(y) + 0.5f - cy) / ry;
      if (dx * dx + dy * dy <= 1.0f) put(x, y, c, alpha);
    }
}

void Canvas::glyph(char ch, int x, int y, int scale, Rgb c) {
  const Glyph* g = find_glyph(ch);
  if (!g) return;
  // rows are drawn top-down in image order; v grows upward on surfaces, so the caller's canvas
  // row 0 is the bottom of the surface: draw mirrored vertically to read upright.
  for (int r = 0; r < 7; ++r)
    for (int k = 0; k < 5; ++k)
      if (g->rows[r] & (1 << (4 - k)))
        rect(x + k * scale, y + (6 - r) * scale, x + (k + 1) * scale, y + (7 - r) * scale, c);
}

void Canvas::text(const std::string& s, int x, int y, int scale, Rgb c) {
  for (char ch : s) {
    glyph(ch, x, y, scale, c);
    x += 6 * scale;
  }
}

// --- Texture -----------------------------------------------------------------------------------

Texture::Texture(const Canvas& c, float size_u, float size_v) : size_u_(size_u), size_v_(size_v) {
  if (!is_pow2(c.w) || !is_pow2(c.h))
    throw std::invalid_argument("texture sides must be powers of two");
  Level l0;
  l0.w = c.w;
  l0.h = c.h;
  l0.rgba.resize(static_cast<std::size_t>(c.w) * c.h);
  for (std::size_t i = 0; i < l0.rgba.size(); ++i)
    l0.rgba[i] = pack(c.px[i * 3], c.px[i * 3 + 1], c.px[i * 3 + 2]);
  levels_.push_back(std::move(l0));
  while (levels_.back().w > 1 && levels_.back().h > 1) {
    const Level& p = levels_.back();
    Level n;
    n.w = p.w / 2;
    n.h = p.h / 2;
    n.rgba.resize(static_cast<std::size_t>(n.w) * n.h);
    for (int y = 0; y < n.h; ++y)
      for (int x = 0; x < n.w; ++x) {
        std::uint32_t s[4] = {p.rgba[static_cast<std::size_t>(2 * y) * p.w + 2 * x],
                              p.rgba[static_cast<std::size_t>(2 * y) * p.w + 2 * x + 1],
                              p.rgba[static_cast<std::size_t>(2 * y + 1) * p.w + 2 * x],
                              p.rgba[static_cast<std::size_t>(2 * y + 1) * p.w + 2 * x + 1]};
        std::uint32_t out = 0;
        for (int ch = 0; ch < 3; ++ch) {
          std::uint32_t sum = 2;
          for (auto v : s) sum += (v >> (8 * ch)) & 0xff;
          out |= (sum / 4) << (8 * ch);
        }
        n.rgba[static_cast<std::size_t>(y) * n.w + x] = out;
      }
    levels_.push_back(std::move(n));
  }
  texels_per_m_u_ = static_cast<float>(c.w) / size_u_;
  texels_per_m_v_ = static_cast<float>(c.h) / size_v_;
  for (auto& l : levels_) {
    l.texels_per_m_u = static_cast<float>(l.w) / size_u_;
    l.texels_per_m_v = static_cast<float>(l.h) / size_v_;
  }
}

void Texture::drop_levels_below(int level) {
  level = std::min(level, static_cast<int>(levels_.size()) - 1);
  for (int i = first_level_; i < level; ++i) {
    auto& px = levels_[static_cast<std::size_t>(i)].rgba;
    px.clear();
    px.shrink_to_fit();
  }
  first_level_ = std::max(first_level_, level);
}

std::size_t Texture::bytes() const {
  std::size_t n = 0;
  for (const auto& l : levels_) n += l.rgba.size() * sizeof(std::uint32_t);
  return n;
}

void Texture::stats(double& mean, double& stddev) const {
  const Level& L = levels_[0];
  if (L.rgba.empty()) {
    mean = stddev = 0;
    return;
  }
  double s = 0, s2 = 0;
  for (auto p : L.rgba) {
    double y = 0.299 * (p & 0xff) + 0.587 * ((p >> 8) & 0xff) + 0.114 * ((p >> 16) & 0xff);
    s += y;
    s2 += y * y;
  }
  double n = static_cast<double>(L.rgba.size());
  mean = s / n;
  stddev = std::sqrt(std::max(0.0, s2 / n - mean * mean));
}

// --- factory -----------------------------------------------------------------------------------

std::shared_ptr<const Texture> make_texture(const TextureSpec& s, std::string& warning) {
  Rng rng(s.seed);
  const std::string& k = s.kind;
  if (k == "photo") {
    cv::Mat img;
    if (!s.file.empty() && std::filesystem::exists(s.file))
      img = cv::imread(s.file, cv::IMREAD_COLOR);
    if (!img.empty()) {
      // nearest powers of two, at most 1024 per side; the aspect stays in size_v
      auto p2 = [](int v) {
        int p = 1;
        while (p * 2 <= std::min(v, 1024)) p *= 2;
        if (p * 3 / 2 < v && p < 1024) p *= 2;
        return p;
      };
      cv::Mat rs;
      cv::resize(img, rs, cv::Size(p2(img.cols), p2(img.rows)), 0, 0, cv::INTER_AREA);
      Canvas c(rs.cols, rs.rows, {});
      // image row 0 is the photo's top; surfaces have v upward: flip rows
      for (int y = 0; y < rs.rows; ++y)
        for (int x = 0; x < rs.cols; ++x) {
          const auto& bgr = rs.at<cv::Vec3b>(rs.rows - 1 - y, x);
          float* p = &c.px[(static_cast<std::size_t>(y) * c.w + x) * 3];
          p[0] = bgr[2], p[1] = bgr[1], p[2] = bgr[0];
        }
      return std::make_shared<Texture>(
          c, s.scale, s.scale * static_cast<float>(img.rows) / static_cast<float>(img.cols));
    }
    warning = "photo texture '" + s.file + "' could not be read; using the procedural rich texture";
    return std::make_shared<Texture>(rich_page(1024, rng), s.scale,
                                     s.scale_v > 0 ? s.scale_v : s.scale);
  }
  const float sv = s.scale_v > 0 ? s.scale_v : s.scale;
  if (k == "rich") return std::make_shared<Texture>(rich_page(1024, rng), s.scale, sv);
  if (k == "weak") return std::make_shared<Texture>(weak_page(512, s, rng), s.scale, sv);
  if (k == "noise") return std::make_shared<Texture>(noise_page(512, s, rng), s.scale, sv);
  if (k == "checker") return std::make_shared<Texture>(checker_page(256, s), s.scale, sv);
  if (k == "marker") return std::make_shared<Texture>(marker_page(512, s), s.scale, sv);
  if (k == "bare") return std::make_shared<Texture>(bare_page(256, s, rng), s.scale, sv);
  if (k == "shirt") return std::make_shared<Texture>(shirt_page(512, s, rng), s.scale, sv);
  if (k == "trousers") return std::make_shared<Texture>(trousers_page(256, s, rng), s.scale, sv);
  if (k == "skin") return std::make_shared<Texture>(skin_page(256, s, rng), s.scale, sv);
  // flat
  Canvas c(4, 4, s.color);
  return std::make_shared<Texture>(c, s.scale, sv);
}

}  // namespace dfg::sim
