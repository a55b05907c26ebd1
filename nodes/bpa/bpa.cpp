#include "bpa.hpp"

#include <spdlog/logger.h>

#include <cmath>
#include <vector>

#include "ball_pivoting_mesher.hpp"
#include "ply_writer.hpp"
#include "surface_sampler.hpp"

namespace dfg::bpa {
namespace {
bool finite(const msg::Point3f& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
bool finite(const msg::Vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
}  // namespace

void Bpa::declare(Contract& c) {
  c.doc(
      "Ball-pivoting densification (thesis 4.2.3): meshes the sparse cloud where an empty ball "
      "of radius rho touches three points, samples the faces into a semi-dense cloud");
  c.input<msg::PointCloud>("cloud",
                           "sparse triangulated points in W and the camera centres that saw them");
  c.output<msg::PointCloud>(
      "dense_cloud",
      "mesh vertices, then area-uniform face samples; the input's stamp and origins");
  c.output<msg::Mesh>("mesh",
                      "the ball-pivoting mesh: vertices used by a face, faces towards the cameras");
  c.param<double>("rho", 0.3, "ball radius (m): faces only where points are this dense")
      .range(0.01, 10.0);
  c.param<double>(
       "spacing", 0.05,
       "face sampling: one point per spacing^2 of area (m); about half the map resolution")
      .range(0.005, 1.0);
  c.param<int>("max_samples", 200000,
               "upper bound on face samples per cloud (spacing grows beyond it)")
      .range(1, 1e8);
  c.param<bool>(
      "use_viewpoints", true,
      "keep only the faces whose empty side faces a camera centre (one layer per seen surface)");
  c.param<std::string>(
      "ply_dir", "",
      "folder to write bpa_<stamp>_mesh.ply and bpa_<stamp>_cloud.ply into ('' for none)");
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name :
       {"dropped_empty", "dropped_nan_origins", "dropped_nan_points", "dropped_no_faces",
        "dropped_too_few_points", "isolated_points", "ply_write_failed", "samples_capped"})
    c.counter(name);
}

Bpa::Bpa(const Params& p)
    : rho_(p.get<double>("rho")),
      spacing_(p.get<double>("spacing")),
      max_samples_(p.get<std::int64_t>("max_samples")),
      use_viewpoints_(p.get<bool>("use_viewpoints")),
      ply_dir_(p.get<std::string>("ply_dir")) {}

void Bpa::process(Context& ctx) {
  auto in = ctx.input<msg::PointCloud>("cloud");
  if (!in) return;
  if (in->points.empty()) {
    ctx.count("dropped_empty");
    ctx.log().warn("cloud at {:.3f} s is empty: nothing to mesh", to_seconds(in->stamp));
    return;
  }
  std::vector<msg::Point3f> points;
  points.reserve(in->points.size());
  for (const auto& p : in->points)
    if (finite(p)) points.push_back(p);
  if (points.size() < in->points.size()) {
    const auto bad = static_cast<std::int64_t>(in->points.size() - points.size());
    ctx.count("dropped_nan_points", bad);
    ctx.log().warn("cloud at {:.3f} s: left out {} non-finite points of {}", to_seconds(in->stamp),
                   bad, in->points.size());
  }
  std::vector<msg::Vec3> views;
  for (const auto& o : in->origins)
    if (finite(o)) views.push_back(o);
  if (views.size() < in->origins.size()) {
    ctx.count("dropped_nan_origins", static_cast<std::int64_t>(in->origins.size() - views.size()));
    ctx.log().warn("cloud at {:.3f} s: left out non-finite camera centres", to_seconds(in->stamp));
  }
  if (points.size() < 3) {
    ctx.count("dropped_too_few_points");
    ctx.log().warn("cloud at {:.3f} s: {} finite points, a face needs 3", to_seconds(in->stamp),
                   points.size());
    return;
  }

  const BallPivotingResult bp =
      ball_pivoting_triangles(points, use_viewpoints_ ? views : std::vector<msg::Vec3>{}, rho_);
  if (bp.triangles.empty()) {
    ctx.count("dropped_no_faces");
    ctx.log().warn("cloud at {:.3f} s: no face from {} points (dimension {}{}), nothing published",
                   to_seconds(in->stamp), points.size(), bp.dimension,
                   bp.dimension < 2 ? ": collinear or coincident" : ": too sparse for rho");
    return;
  }

  // The mesh keeps the vertices some face uses. The dense cloud keeps every point on the surface
  // (face vertices and points inside the noise band under the faces); the others are isolated,
  // mostly outliers (thesis 4.2.3), and left out.
  std::vector<std::int32_t> remap(points.size(), -1);
  msg::Mesh mesh;
  mesh.stamp = in->stamp;
  mesh.origins = in->origins;
  mesh.triangles.reserve(bp.triangles.size());
  for (std::int32_t v : bp.triangles) {
    if (remap[v] < 0) {
      remap[v] = static_cast<std::int32_t>(mesh.vertices.size());
      mesh.vertices.push_back(points[v]);
    }
    mesh.triangles.push_back(remap[v]);
  }
  ctx.count("isolated_points", static_cast<std::int64_t>(points.size() - bp.connected.size()));

  msg::PointCloud dense;
  dense.stamp = in->stamp;
  dense.origins = in->origins;
  dense.frame_id = in->frame_id;
  dense.points.reserve(bp.connected.size());
  for (std::int32_t v : bp.connected) dense.points.push_back(points[v]);
  const auto sampled = sample_triangles(mesh.vertices, mesh.triangles, spacing_,
                                        static_cast<std::uint64_t>(in->stamp) ^ in->seq,
                                        static_cast<std::size_t>(max_samples_), dense.points);
  if (sampled.capped) {
    ctx.count("samples_capped");
    ctx.log().warn(
        "cloud at {:.3f} s: {:.1f} m^2 of faces, sampling spacing raised to {:.3f} m (max_samples)",
        to_seconds(in->stamp), sampled.area, sampled.spacing);
  }

  if (!ply_dir_.empty()) {
    const std::string base = ply_dir_ + "/bpa_" + std::to_string(in->stamp);
    for (const auto& err : {write_ply(base + "_mesh.ply", mesh.vertices, mesh.triangles),
                            write_ply(base + "_cloud.ply", dense.points)}) {
      if (err.empty()) continue;
      ctx.count("ply_write_failed");
      ctx.log().warn("{}", err);
    }
  }
  ctx.publish("mesh", std::move(mesh));
  ctx.publish("dense_cloud", std::move(dense));
}

}  // namespace dfg::bpa

DFG_NODE(dfg::bpa::Bpa, "bpa")
