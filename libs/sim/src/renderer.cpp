#include "dfg_sim/renderer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <system_error>
#include <thread>

namespace dfg::sim {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kEps = 1e-4f;
constexpr int kTile = 16;
constexpr int kMaxThreads = 8;

// One step of the noise's xorshift32 (Marsaglia's 13, 17, 5), linear over GF(2).
inline std::uint32_t xorshift(std::uint32_t x) {
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return x;
}

inline float fast_atan2(float y, float x) {
  float ax = std::abs(x), ay = std::abs(y);
  float mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0.0f) return 0.0f;
  float a = mn / mx, s = a * a;
  float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0) r = 3.14159274f - r;
  return y < 0 ? -r : r;
}

inline Vec3f fast_normalized(const Vec3f& v) {
  float n2 = v.x * v.x + v.y * v.y + v.z * v.z;
  if (n2 <= 0) return {0, 0, 1};
  float inv = 1.0f / std::sqrt(n2);
  return {v.x * inv, v.y * inv, v.z * inv};
}

// part codes: 0 body, 1 bottom cap / first sphere, 2 top cap / second sphere, box faces 0..5
inline float hit_plane(const Vec3f& o, const Vec3f& d) {
  if (std::abs(d.z) < 1e-12f) return kInf;
  float t = -o.z / d.z;
  return t > kEps ? t : kInf;
}

inline float hit_rect(const Vec3f& o, const Vec3f& d, float a, float b) {
  if (std::abs(d.z) < 1e-12f) return kInf;
  float t = -o.z / d.z;
  if (!(t > kEps)) return kInf;
  float x = o.x + t * d.x, y = o.y + t * d.y;
  return (std::abs(x) <= a && std::abs(y) <= b) ? t : kInf;
}

inline float hit_box(const Vec3f& o, const Vec3f& d, float a, float b, float c) {
  float tmin = -kInf, tmax = kInf;
  const float h[3] = {a, b, c}, oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dd[i]) < 1e-12f) {
      if (std::abs(oo[i]) > h[i]) return kInf;
      continue;
    }
    float inv = 1.0f / dd[i];
    float t1 = (-h[i] - oo[i]) * inv, t2 = (h[i] - oo[i]) * inv;
    if (t1 > t2) std::swap(t1, t2);
    tmin = std::max(tmin, t1);
    tmax = std::min(tmax, t2);
    if (tmin > tmax) return kInf;
  }
  if (tmin > kEps) return tmin;
  if (tmax > kEps) return tmax;
  return kInf;
}

// Truncated cone: radius a at z = 0, b at z = c; k = (b - a) / c.
inline float hit_cone(const Vec3f& o, const Vec3f& d, float a, float b, float c, float k,
                      int& part) {
  float best = kInf;
  // side: x^2 + y^2 = (a + k z)^2
  float rz0 = a + k * o.z;
  float A = d.x * d.x + d.y * d.y - k * k * d.z * d.z;
  float B = o.x * d.x + o.y * d.y - k * d.z * rz0;
  float C = o.x * o.x + o.y * o.y - rz0 * rz0;
  float roots[2];
  int n = 0;
  if (std::abs(A) > 1e-9f) {
    float disc = B * B - A * C;
    if (disc >= 0) {
      float sq = std::sqrt(disc);
      roots[0] = (-B - sq) / A;
      roots[1] = (-B + sq) / A;
      if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
      n = 2;
    }
  } else if (std::abs(B) > 1e-12f) {
    roots[0] = -C / (2 * B);
    n = 1;
  }
  for (int i = 0; i < n; ++i) {
    float t = roots[i];
    if (t <= kEps) continue;
    float z = o.z + t * d.z;
    if (z >= 0 && z <= c && a + k * z >= 0) {
      best = t;
      part = 0;
      break;
    }
  }
  if (std::abs(d.z) > 1e-12f) {
    float t0 = -o.z / d.z;  // bottom cap
    if (t0 > kEps && t0 < best) {
      float x = o.x + t0 * d.x, y = o.y + t0 * d.y;
      if (x * x + y * y <= a * a) best = t0, part = 1;
    }
    float t1 = (c - o.z) / d.z;  // top cap
    if (b > 0 && t1 > kEps && t1 < best) {
      float x = o.x + t1 * d.x, y = o.y + t1 * d.y;
      if (x * x + y * y <= b * b) best = t1, part = 2;
    }
  }
  return best;
}

inline float hit_sphere(const Vec3f& o, const Vec3f& d, float cz, float r) {
  Vec3f oc{o.x, o.y, o.z - cz};
  float b = dot(oc, d), c = dot(oc, oc) - r * r;
  float disc = b * b - c;
  if (disc < 0) return kInf;
  float sq = std::sqrt(disc);
  float t = -b - sq;
  if (t > kEps) return t;
  t = -b + sq;
  return t > kEps ? t : kInf;
}

// Capsule: segment (0,0,0)-(0,0,c), radius a.
inline float hit_capsule(const Vec3f& o, const Vec3f& d, float a, float c, int& part) {
  float best = kInf;
  float A = d.x * d.x + d.y * d.y;
  if (c > 0 && A > 1e-12f) {
    float B = o.x * d.x + o.y * d.y, C = o.x * o.x + o.y * o.y - a * a;
    float disc = B * B - A * C;
    if (disc >= 0) {
      float sq = std::sqrt(disc);
      float ts[2] = {(-B - sq) / A, (-B + sq) / A};
      for (float t : ts) {
        if (t <= kEps) continue;
        float z = o.z + t * d.z;
        if (z >= 0 && z <= c) {
          best = t;
          part = 0;
        }
        break;  // only the first positive root can be the entry
      }
    }
  }
  float t0 = hit_sphere(o, d, 0, a);
  if (t0 < best) best = t0, part = 1;
  if (c > 0) {
    float t1 = hit_sphere(o, d, c, a);
    if (t1 < best) best = t1, part = 2;
  }
  return best;
}

}  // namespace

Renderer::Renderer(std::shared_ptr<const Scene> scene, const msg::CameraModel& camera,
                   RenderSettings settings)
    : scene_(std::move(scene)),
      textures_(scene_, settings.kept_textures),
      cam_(camera),
      settings_(settings),
      w_(camera.width),
      h_(camera.height) {
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  rx_.resize(n);
  ry_.resize(n);
  rz_.resize(n);
  valid_.resize(n);
  for (int v = 0; v < h_; ++v)
    for (int u = 0; u < w_; ++u) {
      std::size_t i = static_cast<std::size_t>(v) * w_ + u;
      auto r = cam_.ray(u, v);
      // a valid ray must reproject onto its own pixel (rejects the fold of strong distortion)
      bool ok = false;
      if (r) {
        auto px = cam_.project(*r);
        ok = px && std::abs(px->u - u) < 1e-3 && std::abs(px->v - v) < 1e-3;
      }
      valid_[i] = ok;
      rx_[i] = ok ? static_cast<float>(r->x) : 0;
      ry_[i] = ok ? static_cast<float>(r->y) : 0;
      rz_[i] = ok ? static_cast<float>(r->z) : 1;
    }
  for (int y0 = 0; y0 < h_; y0 += kTile)
    for (int x0 = 0; x0 < w_; x0 += kTile) {
      Tile t{x0, y0, std::min(w_, x0 + kTile), std::min(h_, y0 + kTile), {}, 1, 0, false};
      Vec3 sum{0, 0, 0};
      for (int y = t.y0; y < t.y1; ++y)
        for (int x = t.x0; x < t.x1; ++x) {
          std::size_t i = static_cast<std::size_t>(y) * w_ + x;
          if (valid_[i]) sum += Vec3{rx_[i], ry_[i], rz_[i]}, t.any = true;
        }
      Vec3 axis = normalized(sum);
      double cmin = 1;
      for (int y = t.y0; y < t.y1; ++y)
        for (int x = t.x0; x < t.x1; ++x) {
          std::size_t i = static_cast<std::size_t>(y) * w_ + x;
          if (valid_[i]) cmin = std::min(cmin, dot(axis, Vec3{rx_[i], ry_[i], rz_[i]}));
        }
      cmin = std::max(-1.0, cmin - 1e-6);  // float margin
      t.axis = Vec3f(axis);
      t.cos_t = static_cast<float>(cmin);
      t.sin_t = static_cast<float>(std::sqrt(std::max(0.0, 1 - cmin * cmin)));
      tiles_.push_back(t);
    }
  pixel_angle_ = static_cast<float>(1.0 / std::max(camera.fx, camera.fy));

  threads_ = settings_.threads > 0
                 ? settings_.threads
                 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads_ = std::clamp(threads_, 1, std::min(kMaxThreads, static_cast<int>(tiles_.size())));
  if (threads_ > 1 && settings_.noise_std > 0) {
    // Where each tile's noise starts: the serial pass draws once per valid pixel and channel,
    // tile after tile. pow[k] = A^(2^k) for the step matrix A; jump(t+1) = A^n(t) jump(t).
    const int draws_per_pixel = settings_.encoding == msg::Image::Encoding::kGray8 ? 1 : 3;
    std::vector<BitMatrix> pow(1);
    for (int j = 0; j < 32; ++j) pow[0].col[j] = xorshift(1u << j);
    auto advance = [&](std::uint32_t x, std::size_t steps) {
      for (std::size_t k = 0; steps != 0; ++k, steps >>= 1) {
        while (pow.size() <= k) {
          BitMatrix sq;
          for (int j = 0; j < 32; ++j) sq.col[j] = pow.back().apply(pow.back().col[j]);
          pow.push_back(sq);
        }
        if (steps & 1u) x = pow[k].apply(x);
      }
      return x;
    };
    BitMatrix jump;
    for (int j = 0; j < 32; ++j) jump.col[j] = 1u << j;
    noise_jump_.reserve(tiles_.size());
    for (const Tile& t : tiles_) {
      noise_jump_.push_back(jump);
      std::size_t draws = 0;
      for (int y = t.y0; y < t.y1; ++y)
        for (int x = t.x0; x < t.x1; ++x) draws += valid_[static_cast<std::size_t>(y) * w_ + x];
      draws *= static_cast<std::size_t>(draws_per_pixel);
      for (auto& c : jump.col) c = advance(c, draws);
    }
  }
}

std::uint32_t Renderer::BitMatrix::apply(std::uint32_t x) const {
  std::uint32_t y = 0;
  for (int j = 0; x != 0; ++j, x >>= 1)
    if (x & 1u) y ^= col[j];
  return y;
}

// What the pixel pass of one frame reads, shared by the threads (read only).
struct Renderer::PixelPass {
  Vec3f sky_row;
  Rgb zen, hor;
  float ambient, diffuse, noise_k;
  bool noisy, gray;
  std::uint8_t* out;
  float* dep;
};

void Renderer::render(const Rigid& T_SC, double t, std::uint64_t noise_seed, msg::Image& image,
                      msg::Image* depth) {
  const Scene& sc = *scene_;
  const bool gray = settings_.encoding == msg::Image::Encoding::kGray8;
  const int ch = gray ? 1 : 3;
  image.width = w_;
  image.height = h_;
  image.step = w_ * ch;
  image.encoding = gray ? msg::Image::Encoding::kGray8 : msg::Image::Encoding::kBgr8;
  image.camera = cam_.msg();
  image.data.assign(static_cast<std::size_t>(image.step) * h_, 0);
  float* dep = nullptr;
  if (depth) {
    depth->width = w_;
    depth->height = h_;
    depth->step = w_ * 4;
    depth->encoding = msg::Image::Encoding::kDepth32F;
    depth->camera = cam_.msg();
    depth->data.assign(static_cast<std::size_t>(depth->step) * h_, 0);
    dep = reinterpret_cast<float*>(depth->data.data());
  }

  // --- per frame: shapes into the camera
  const Mat3 R_CS = T_SC.R.transposed();
  fs_.clear();
  for (const auto& obj : sc.objects) {
    if (!obj.active(t)) continue;
    for (int si : obj.shapes) {
      const Shape& s = sc.shapes[static_cast<std::size_t>(si)];
      const Mat3 R_LS = s.pose.R.transposed();
      FrameShape f;
      f.kind = s.kind;
      f.M = (R_LS * T_SC.R).cast<float>();
      f.o = Vec3f(R_LS * (T_SC.t - s.pose.t));
      f.light = Vec3f(R_LS * sc.sun_direction);
      f.a = static_cast<float>(s.a);
      f.b = static_cast<float>(s.b);
      f.c = static_cast<float>(s.c);
      f.k = s.kind == ShapeKind::kCone ? static_cast<float>((s.b - s.a) / s.c) : 0.0f;
      f.tex = nullptr;
      f.tex_index = s.texture;
      f.tex_r = s.kind == ShapeKind::kCone ? static_cast<float>((s.a + s.b) / 2)
                                           : static_cast<float>(s.a);
      f.plane_above = f.o.z > 0;
      f.infinite = !std::isfinite(s.bound_radius);
      f.bound_c = f.infinite ? Vec3f{} : Vec3f(R_CS * (s.bound_center - T_SC.t));
      f.bound_r = f.infinite ? 0.0f : static_cast<float>(s.bound_radius);
      double dn = Scene::distance(s, T_SC.t);
      f.near = static_cast<float>(s.kind == ShapeKind::kPlane ? std::abs(dn) : std::max(0.0, dn)) *
               0.999f;
      fs_.push_back(f);
    }
  }
  if (fs_.size() > 65535) fs_.resize(65535);

  // --- per tile: candidate shapes
  cand_.clear();
  cand_begin_.assign(tiles_.size() + 1, 0);
  for (std::size_t ti = 0; ti < tiles_.size(); ++ti) {
    const Tile& tl = tiles_[ti];
    cand_begin_[ti] = static_cast<int>(cand_.size());
    if (!tl.any) continue;
    for (std::size_t k = 0; k < fs_.size(); ++k) {
      const FrameShape& f = fs_[k];
      bool keep;
      if (f.infinite) {
        // the plane's normal in C is row 2 of M; some ray of the cone must head towards it
        Vec3f nz{f.M(2, 0), f.M(2, 1), f.M(2, 2)};
        float az = dot(nz, tl.axis);
        keep = f.plane_above ? az < tl.sin_t : -az < tl.sin_t;
      } else {
        float dist = norm(f.bound_c);
        if (dist <= f.bound_r) {
          keep = true;
        } else {
          float cphi = dot(tl.axis, f.bound_c) / dist;
          float sa = f.bound_r / dist, ca = std::sqrt(std::max(0.0f, 1 - sa * sa));
          // phi <= theta + alpha  <=>  cos(phi) >= cos(theta + alpha) (when theta + alpha < pi)
          float c_sum = tl.cos_t * ca - tl.sin_t * sa;
          bool wide = tl.cos_t < -ca;  // theta + alpha >= pi
          keep = wide || cphi >= c_sum;
        }
      }
      if (keep) {
        // kept sorted by `near`, so a pixel can stop once the next shape is farther than its hit
        cand_.push_back(static_cast<std::uint16_t>(k));
        for (std::size_t j = cand_.size() - 1;
             j > static_cast<std::size_t>(cand_begin_[ti]) && fs_[cand_[j - 1]].near > f.near; --j)
          std::swap(cand_[j], cand_[j - 1]);
      }
    }
  }
  cand_begin_[tiles_.size()] = static_cast<int>(cand_.size());
  // textures of the shapes in view only (a scene loaded on demand builds them now)
  ++frame_;
  for (std::uint16_t k : cand_) {
    FrameShape& f = fs_[k];
    // every pixel's footprint is at least near * pixel_angle_ (its hit is no nearer than the
    // shape's nearest point, and oblique incidence only widens it): the finest level it reads
    if (!f.tex && f.tex_index >= 0)
      f.tex = textures_.get(f.tex_index, frame_, f.near * pixel_angle_);
  }
  textures_.trim(frame_);

  // --- per pixel
  PixelPass pass;
  pass.sky_row = {static_cast<float>(T_SC.R(2, 0)), static_cast<float>(T_SC.R(2, 1)),
                  static_cast<float>(T_SC.R(2, 2))};
  pass.zen = sc.sky_zenith;
  pass.hor = sc.sky_horizon;
  pass.ambient = static_cast<float>(sc.ambient);
  pass.diffuse = 1.0f - pass.ambient;
  // noise: the sum of the 4 bytes of a 32-bit xorshift draw (Irwin-Hall, std 147.8 per unit)
  pass.noise_k = static_cast<float>(settings_.noise_std / 147.8005);
  pass.noisy = settings_.noise_std > 0;
  pass.gray = gray;
  pass.out = image.data.data();
  pass.dep = dep;
  const std::uint32_t rs0 = static_cast<std::uint32_t>(noise_seed ^ (noise_seed >> 32)) | 1u;

  if (threads_ == 1) {
    std::uint32_t rs = rs0;  // one sequence through the tiles in order
    for (std::size_t ti = 0; ti < tiles_.size(); ++ti)
      if (tiles_[ti].any) render_tile(pass, ti, rs);
    return;
  }
  // Tiles handed out one at a time (their costs differ: sky against shapes); each starts its
  // noise where the serial pass would have it.
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (;;) {
      const std::size_t ti = next.fetch_add(1, std::memory_order_relaxed);
      if (ti >= tiles_.size()) return;
      if (!tiles_[ti].any) continue;
      std::uint32_t rs = pass.noisy ? noise_jump_[ti].apply(rs0) : rs0;
      render_tile(pass, ti, rs);
    }
  };
  std::vector<std::thread> helpers;
  helpers.reserve(static_cast<std::size_t>(threads_ - 1));
  try {
    for (int k = 1; k < threads_; ++k) helpers.emplace_back(work);
  } catch (const std::system_error&) {
    // no thread to be had: the caller's thread takes the tiles the helpers did not
  }
  work();
  for (auto& helper : helpers) helper.join();
}

void Renderer::render_tile(const PixelPass& pass, std::size_t ti, std::uint32_t& rs) const {
  const Tile& tl = tiles_[ti];
  const std::uint16_t* cb = cand_.data() + cand_begin_[ti];
  const int nc = cand_begin_[ti + 1] - cand_begin_[ti];
  const Vec3f sky_row = pass.sky_row;
  const Rgb zen = pass.zen, hor = pass.hor;
  const float ambient = pass.ambient, diffuse = pass.diffuse, noise_k = pass.noise_k;
  const bool noisy = pass.noisy, gray = pass.gray;
  std::uint8_t* out = pass.out;
  float* dep = pass.dep;
  auto noise = [&]() {
    rs = xorshift(rs);
    int s = static_cast<int>(rs & 0xff) + static_cast<int>((rs >> 8) & 0xff) +
            static_cast<int>((rs >> 16) & 0xff) + static_cast<int>(rs >> 24) - 510;
    return static_cast<float>(s) * noise_k;
  };
  auto q8 = [](float v) {
    v = v < 0 ? 0 : v > 255 ? 255 : v;
    // v is clamped to [0, 255] first, so adding a half rounds to nearest
    return static_cast<std::uint8_t>(v + 0.5f);  // NOLINT(bugprone-incorrect-roundings)
  };
  for (int y = tl.y0; y < tl.y1; ++y) {
    for (int x = tl.x0; x < tl.x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w_ + x;
      if (!valid_[i]) continue;
      const Vec3f d{rx_[i], ry_[i], rz_[i]};
      float best = kInf;
      int bk = -1, bpart = 0;
      Vec3f bd;
      for (int c = 0; c < nc; ++c) {
        const FrameShape& f = fs_[cb[c]];
        if (f.near >= best) break;
        const Vec3f dl = f.M * d;
        int part = 0;
        float th;
        switch (f.kind) {
          case ShapeKind::kPlane:
            th = hit_plane(f.o, dl);
            break;
          case ShapeKind::kRect:
            th = hit_rect(f.o, dl, f.a, f.b);
            break;
          case ShapeKind::kBox:
            th = hit_box(f.o, dl, f.a, f.b, f.c);
            break;
          case ShapeKind::kCone:
            th = hit_cone(f.o, dl, f.a, f.b, f.c, f.k, part);
            break;
          default:
            th = hit_capsule(f.o, dl, f.a, f.c, part);
            break;
        }
        if (th < best) {
          best = th;
          bk = cb[c];
          bpart = part;
          bd = dl;
        }
      }
      Rgb col;
      if (bk < 0) {
        float up = dot(sky_row, d);
        float s = up > 0 ? std::sqrt(up) : 0.0f;
        float dim = up < 0 ? 0.85f : 1.0f;
        col = {(hor.r + (zen.r - hor.r) * s) * dim, (hor.g + (zen.g - hor.g) * s) * dim,
               (hor.b + (zen.b - hor.b) * s) * dim};
      } else {
        const FrameShape& f = fs_[static_cast<std::size_t>(bk)];
        const Vec3f p = f.o + bd * best;
        Vec3f n{0, 0, 1};
        float u = 0, v = 0;
        switch (f.kind) {
          case ShapeKind::kPlane:
            u = p.x, v = p.y;
            break;
          case ShapeKind::kRect:
            u = p.x + f.a, v = p.y + f.b;
            break;
          case ShapeKind::kBox: {
            float qx = std::abs(p.x) / f.a, qy = std::abs(p.y) / f.b, qz = std::abs(p.z) / f.c;
            // u runs to the right as seen from outside each side face, v upward
            if (qx >= qy && qx >= qz) {
              n = {p.x > 0 ? 1.0f : -1.0f, 0, 0};
              u = p.x > 0 ? p.y + f.b : f.b - p.y, v = p.z + f.c;
            } else if (qy >= qz) {
              n = {0, p.y > 0 ? 1.0f : -1.0f, 0};
              u = p.y > 0 ? f.a - p.x : p.x + f.a, v = p.z + f.c;
            } else {
              n = {0, 0, p.z > 0 ? 1.0f : -1.0f};
              u = p.x + f.a, v = p.y + f.b;
            }
            break;
          }
          case ShapeKind::kCone:
            if (bpart == 0) {
              n = fast_normalized(Vec3f{p.x, p.y, -f.k * (f.a + f.k * p.z)});
              u = fast_atan2(p.y, p.x) * f.tex_r, v = p.z;
            } else {
              n = {0, 0, bpart == 1 ? -1.0f : 1.0f};
              u = p.x, v = p.y;
            }
            break;
          default:  // capsule
            if (bpart == 0)
              n = fast_normalized(Vec3f{p.x, p.y, 0});
            else
              n = fast_normalized(Vec3f{p.x, p.y, bpart == 1 ? p.z : p.z - f.c});
            u = fast_atan2(p.y, p.x) * f.tex_r, v = p.z + f.a;
            break;
        }
        float nd = dot(n, bd);
        if (nd > 0) n = -n, nd = -nd;
        float lambert = std::max(0.0f, dot(n, f.light));
        float shade = ambient + diffuse * lambert;
        float footprint = best * pixel_angle_ / std::max(0.15f, -nd);
        Rgb tc = f.tex ? f.tex->sample(u, v, footprint) : Rgb{200, 200, 200};
        col = {tc.r * shade, tc.g * shade, tc.b * shade};
        if (dep) dep[i] = best * d.z;
      }
      if (gray) {
        float yv = 0.299f * col.r + 0.587f * col.g + 0.114f * col.b;
        if (noisy) yv += noise();
        out[i] = q8(yv);
      } else {
        std::uint8_t* o3 = out + i * 3;
        if (noisy) {
          o3[0] = q8(col.b + noise());
          o3[1] = q8(col.g + noise());
          o3[2] = q8(col.r + noise());
        } else {
          o3[0] = q8(col.b);
          o3[1] = q8(col.g);
          o3[2] = q8(col.r);
        }
      }
    }
  }
}

}  // namespace dfg::sim
