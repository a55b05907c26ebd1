#include "surface_sampler.hpp"

#include <cmath>

namespace dfg::bpa {
namespace {

// splitmix64: small, fast, and the same sequence on every platform.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

double face_area(const msg::Point3f& a, const msg::Point3f& b, const msg::Point3f& c) {
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return 0.5 * std::sqrt(nx * nx + ny * ny + nz * nz);
}

}  // namespace

double mesh_area(const std::vector<msg::Point3f>& vertices,
                 const std::vector<std::int32_t>& triangles) {
  double area = 0;
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3)
    area +=
        face_area(vertices[triangles[t]], vertices[triangles[t + 1]], vertices[triangles[t + 2]]);
  return area;
}

SamplingResult sample_triangles(const std::vector<msg::Point3f>& vertices,
                                const std::vector<std::int32_t>& triangles, double spacing,
                                std::uint64_t seed, std::size_t max_samples,
                                std::vector<msg::Point3f>& out) {
  SamplingResult r;
  r.area = mesh_area(vertices, triangles);
  r.spacing = spacing;
  double density = 1.0 / (spacing * spacing);
  if (r.area * density > static_cast<double>(max_samples)) {
    density = static_cast<double>(max_samples) / r.area;
    r.spacing = 1.0 / std::sqrt(density);
    r.capped = true;
  }
  Rng rng{seed};
  const std::size_t before = out.size();
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const msg::Point3f& a = vertices[triangles[t]];
    const msg::Point3f& b = vertices[triangles[t + 1]];
    const msg::Point3f& c = vertices[triangles[t + 2]];
    const auto n = static_cast<std::size_t>(face_area(a, b, c) * density + rng.uniform());
    for (std::size_t k = 0; k < n && out.size() - before < max_samples; ++k) {
      // uniform over the triangle: sqrt of the first variate (Osada et al. 2002)
      const double s = std::sqrt(rng.uniform()), u = rng.uniform();
      const double wa = 1 - s, wb = s * (1 - u), wc = s * u;
      out.push_back({static_cast<float>(wa * a.x + wb * b.x + wc * c.x),
                     static_cast<float>(wa * a.y + wb * b.y + wc * c.y),
                     static_cast<float>(wa * a.z + wb * b.z + wc * c.z)});
    }
  }
  r.samples = out.size() - before;
  return r;
}

}  // namespace dfg::bpa
