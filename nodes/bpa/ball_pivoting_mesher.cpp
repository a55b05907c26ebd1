// The only translation unit of the bpa node that includes CGAL (10-35 s to compile).
#include "ball_pivoting_mesher.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <utility>

namespace dfg::bpa {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, Kernel>;
using CellBase =
    CGAL::Triangulation_cell_base_with_info_3<unsigned char, Kernel,
                                              CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

using V3 = std::array<double, 3>;
V3 vec(const Point& p) { return {p.x(), p.y(), p.z()}; }
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

BallPivotingResult ball_pivoting_triangles(const std::vector<msg::Point3f>& points,
                                           const std::vector<msg::Vec3>& viewpoints, double rho) {
  BallPivotingResult out;
  std::vector<std::pair<Point, std::uint32_t>> input;
  input.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    input.emplace_back(Point(points[i].x, points[i].y, points[i].z), static_cast<std::uint32_t>(i));
  Delaunay dt(input.begin(), input.end());  // spatially sorted insertion; duplicates merge
  out.dimension = dt.dimension();
  if (dt.dimension() < 2) return out;  // collinear (or fewer than 3 distinct points): no triangle

  const double alpha = rho * rho;
  const auto compare_squared_radius = Kernel().compare_squared_radius_3_object();
  const auto side_of_bounded_sphere = Kernel().side_of_bounded_sphere_3_object();

  std::vector<unsigned char> used(points.size(), 0);
  auto finish = [&] {
    // Canonical order: CGAL's facet iteration order is not the same from run to run for the
    // same points (two live runs of one flight gave other orders), and the face sampler draws
    // its random numbers in triangle order, so the dense cloud differed between identical runs.
    // Each triangle is rotated to start at its smallest index (keeps its winding), then sorted.
    std::vector<std::array<std::int32_t, 3>> tris(out.triangles.size() / 3);
    for (std::size_t t = 0; t < tris.size(); ++t) {
      std::array<std::int32_t, 3> x{out.triangles[3 * t], out.triangles[3 * t + 1],
                                    out.triangles[3 * t + 2]};
      while (x[0] > x[1] || x[0] > x[2]) x = {x[1], x[2], x[0]};
      tris[t] = x;
    }
    std::sort(tris.begin(), tris.end());
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) out.triangles[3 * t + k] = tris[t][k];
    for (auto k : out.triangles) used[k] = 1;
    for (std::size_t k = 0; k < used.size(); ++k)
      if (used[k]) out.connected.push_back(static_cast<std::int32_t>(k));
  };

  std::vector<V3> views;
  for (const auto& v : viewpoints) views.push_back({v.x, v.y, v.z});
  V3 view_mean{0, 0, 0};
  for (const auto& v : views)
    for (int k = 0; k < 3; ++k) view_mean[k] += v[k] / static_cast<double>(views.size());

  // Emits a facet, its normal `n` towards the viewpoints (or as it comes when there are none).
  auto emit = [&](const Delaunay::Cell_handle& c, int i, const V3& n) {
    std::array<std::uint32_t, 3> idx{c->vertex((i + 1) & 3)->info(), c->vertex((i + 2) & 3)->info(),
                                     c->vertex((i + 3) & 3)->info()};
    const V3 pa = vec(c->vertex((i + 1) & 3)->point()), pb = vec(c->vertex((i + 2) & 3)->point()),
             pc = vec(c->vertex((i + 3) & 3)->point());
    const V3 winding = cross(sub(pb, pa), sub(pc, pa));  // normal of the order (a, b, c)
    if (dot(winding, n) < 0) std::swap(idx[1], idx[2]);
    for (auto k : idx) out.triangles.push_back(static_cast<std::int32_t>(k));
  };
  auto towards_views = [&](V3 n, const V3& a) {
    if (!views.empty() && dot(n, sub(view_mean, a)) < 0) n = {-n[0], -n[1], -n[2]};
    return n;
  };

  if (dt.dimension() == 2) {
    // All points on one plane: a ball of radius rho through three of them meets the plane in
    // their circumcircle, which is empty for every Delaunay triangle; so the ball-pivoting
    // triangles are the Delaunay triangles with circumradius <= rho.
    for (auto f = dt.finite_facets_begin(); f != dt.finite_facets_end(); ++f) {
      const auto c = f->first;
      const int i = f->second;
      const Point& p = c->vertex((i + 1) & 3)->point();
      const Point& q = c->vertex((i + 2) & 3)->point();
      const Point& r = c->vertex((i + 3) & 3)->point();
      if (compare_squared_radius(p, q, r, alpha) == CGAL::POSITIVE) continue;
      ++out.singular_facets;
      const V3 a = vec(p);
      emit(c, i, towards_views(cross(sub(vec(q), a), sub(vec(r), a)), a));
    }
    finish();
    return out;
  }

  // Cells: interior when their (empty) circumsphere has radius <= rho.
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (dt.is_infinite(c)) {
      c->info() = 0;
      continue;
    }
    const bool interior =
        compare_squared_radius(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                               c->vertex(3)->point(), alpha) != CGAL::POSITIVE;
    c->info() = interior ? 1 : 0;
    if (interior) {
      ++out.interior_cells;
      for (int k = 0; k < 4; ++k) used[c->vertex(k)->info()] = 1;
    }
  }

  // Facets, classified as CGAL's Fixed_alpha_shape_3 does (same predicates, same result; checked
  // facet by facet against it while writing this): interior (2 interior cells), regular (1),
  // singular (0, but the facet's smallest circumscribing ball has radius <= rho and is empty),
  // exterior otherwise.
  for (auto f = dt.finite_facets_begin(); f != dt.finite_facets_end(); ++f) {
    const auto c = f->first;
    const int i = f->second;
    const auto n = c->neighbor(i);
    const int mi = dt.mirror_index(c, i);
    const int interior = c->info() + n->info();
    if (interior == 2) continue;
    const Point& p = c->vertex((i + 1) & 3)->point();
    const Point& q = c->vertex((i + 2) & 3)->point();
    const Point& r = c->vertex((i + 3) & 3)->point();
    const V3 a = vec(p);
    const V3 normal = cross(sub(vec(q), a), sub(vec(r), a));
    if (interior == 1) {
      ++out.regular_facets;
      // outward: away from the interior cell's fourth vertex, into the empty side
      const Point& inner = c->info() ? c->vertex(i)->point() : n->vertex(mi)->point();
      V3 outward = normal;
      if (dot(outward, sub(vec(inner), a)) > 0) outward = {-normal[0], -normal[1], -normal[2]};
      if (!views.empty()) {
        bool seen = false;
        for (const auto& v : views) seen = seen || dot(outward, sub(v, a)) > 0;
        if (!seen) {
          ++out.back_facing_facets;
          continue;
        }
      }
      emit(c, i, outward);
      continue;
    }
    if (compare_squared_radius(p, q, r, alpha) == CGAL::POSITIVE) continue;
    // Gabriel: the smallest ball through p, q, r holds neither opposite vertex (the Delaunay
    // property makes those two the only candidates).
    if (!dt.is_infinite(c->vertex(i)) &&
        side_of_bounded_sphere(p, q, r, c->vertex(i)->point()) == CGAL::ON_BOUNDED_SIDE)
      continue;
    if (!dt.is_infinite(n->vertex(mi)) &&
        side_of_bounded_sphere(p, q, r, n->vertex(mi)->point()) == CGAL::ON_BOUNDED_SIDE)
      continue;
    ++out.singular_facets;
    emit(c, i, towards_views(normal, a));
  }
  finish();
  return out;
}

}  // namespace dfg::bpa
