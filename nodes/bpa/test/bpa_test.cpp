// bpa node: meshes of sampled surfaces of known size (plane, cylinder), outliers, bad input.
#include <gtest/gtest.h>

#include <cstdlib>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include "ball_pivoting_mesher.hpp"
#include "bpa.hpp"
#include "dfg/testing.hpp"
#include "surface_sampler.hpp"

using dfg::msg::Mesh;
using dfg::msg::Point3f;
using dfg::msg::PointCloud;
using dfg::msg::Vec3;
using dfg::testing::NodeRunner;

namespace {

constexpr double kPi = 3.14159265358979323846;

// 2 m x 1 m plane z = 3 (x in [0, 2], y in [0, 1]) seen by two cameras at z = 0.
PointCloud plane_cloud(int n, double noise, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> nz(0, noise > 0 ? noise : 1);
  PointCloud c;
  c.stamp = 1'000'000'123;
  c.origins = {{0.9, 0.5, 0.0}, {1.1, 0.5, 0.0}};
  for (int i = 0; i < n; ++i)
    c.points.push_back({static_cast<float>(2 * u(rng)), static_cast<float>(u(rng)),
                        static_cast<float>(3 + (noise > 0 ? nz(rng) : 0.0))});
  return c;
}

// Lateral surface of a cylinder: axis along y through (0, *, 3), radius 0.5, y in [0, 1].
// The same plane, exactly flat: a jittered 0.05 m grid whose border points lie on the edges.
PointCloud flat_grid_cloud() {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> j(-0.015, 0.015);
  PointCloud c;
  c.stamp = 3;
  c.origins = {{0.9, 0.5, 0.0}, {1.1, 0.5, 0.0}};
  for (int i = 0; i <= 40; ++i)
    for (int k = 0; k <= 20; ++k) {
      const double x = (i == 0 || i == 40) ? i * 0.05 : i * 0.05 + j(rng);
      const double y = (k == 0 || k == 20) ? k * 0.05 : k * 0.05 + j(rng);
      c.points.push_back({static_cast<float>(x), static_cast<float>(y), 3.0f});
    }
  return c;
}

PointCloud cylinder_cloud(int n, double noise, unsigned seed = 2) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> nz(0, noise);
  PointCloud c;
  c.stamp = 2'000'000'000;
  c.origins = {{0.9, 0.5, 0.0}, {1.1, 0.5, 0.0}};
  for (int i = 0; i < n; ++i) {
    const double th = 2 * kPi * u(rng), r = 0.5 + nz(rng);
    c.points.push_back({static_cast<float>(r * std::cos(th)), static_cast<float>(u(rng)),
                        static_cast<float>(3 + r * std::sin(th))});
  }
  return c;
}

NodeRunner run_bpa(const PointCloud& cloud, dfg::Value::Map params = {}) {
  auto r = NodeRunner::of<dfg::bpa::Bpa>(std::move(params));
  r.push("cloud", cloud);
  r.step();
  return r;
}

// True when (x, y) lies in the xy projection of some face.
bool covered_xy(const Mesh& m, double x, double y) {
  for (std::size_t t = 0; t < m.triangles.size(); t += 3) {
    const Point3f& a = m.vertices[m.triangles[t]];
    const Point3f& b = m.vertices[m.triangles[t + 1]];
    const Point3f& c = m.vertices[m.triangles[t + 2]];
    auto side = [&](const Point3f& p, const Point3f& q) {
      return (q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x);
    };
    const double s1 = side(a, b), s2 = side(b, c), s3 = side(c, a);
    if ((s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0)) return true;
  }
  return false;
}

}  // namespace

TEST(Bpa, PlaneIsCoveredOnceWithItsTrueArea) {
  auto cloud = plane_cloud(1000, 0.01);
  auto r = run_bpa(cloud);
  auto mesh = r.last<Mesh>("mesh");
  ASSERT_TRUE(mesh);
  const double area = dfg::bpa::mesh_area(mesh->vertices, mesh->triangles);
  EXPECT_NEAR(area, 2.0, 0.04 * 2.0) << "true area 2 m^2";
  // every point of the sample is on the surface (none is isolated at this density): the points
  // on the camera side of the 1 cm noise band are face vertices, the others lie under the faces
  EXPECT_EQ(r.counter("isolated_points"), 0);
  EXPECT_GT(mesh->vertices.size(), 250u);
  EXPECT_LE(mesh->vertices.size(), cloud.points.size());
  // the interior of the rectangle is covered
  int uncovered = 0;
  for (double x = 0.1; x <= 1.9; x += 0.1)
    for (double y = 0.1; y <= 0.9; y += 0.1) uncovered += !covered_xy(*mesh, x, y);
  EXPECT_EQ(uncovered, 0);
  // faces point towards the cameras (normal z < 0)
  int towards = 0;
  for (std::size_t t = 0; t < mesh->triangles.size(); t += 3) {
    const Point3f& a = mesh->vertices[mesh->triangles[t]];
    const Point3f& b = mesh->vertices[mesh->triangles[t + 1]];
    const Point3f& c = mesh->vertices[mesh->triangles[t + 2]];
    const double nz = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    towards += nz < 0;
  }
  EXPECT_GT(towards, 0.99 * static_cast<double>(mesh->triangles.size() / 3));
}

TEST(Bpa, DenseCloudLiesOnThePlaneWithTheRequestedDensity) {
  auto cloud = plane_cloud(1000, 0.01);
  auto r = run_bpa(cloud, {{"spacing", 0.05}});
  auto dense = r.last<PointCloud>("dense_cloud");
  ASSERT_TRUE(dense);
  EXPECT_EQ(dense->stamp, cloud.stamp);
  ASSERT_EQ(dense->origins.size(), 2u);
  EXPECT_EQ(dense->origins[0], cloud.origins[0]);
  EXPECT_EQ(dense->origins[1], cloud.origins[1]);
  // the 1000 original points come first, then 1 sample per 0.05^2 m^2 of the ~2 m^2 of faces
  const double samples = static_cast<double>(dense->points.size() - cloud.points.size());
  EXPECT_NEAR(samples, 2.0 / (0.05 * 0.05), 0.06 * 800);
  double max_dev = 0;
  for (const auto& p : dense->points) {
    max_dev = std::max(max_dev, std::abs(p.z - 3.0));
    EXPECT_GE(p.x, -0.05);
    EXPECT_LE(p.x, 2.05);
    EXPECT_GE(p.y, -0.05);
    EXPECT_LE(p.y, 1.05);
  }
  EXPECT_LT(max_dev, 0.05);  // noise sigma 0.01 m: faces stay within the noise band
}

TEST(Bpa, CylinderAreaAndSamplesOnTheSurface) {
  auto cloud = cylinder_cloud(1000, 0.005);
  auto r = run_bpa(cloud);
  auto mesh = r.last<Mesh>("mesh");
  auto dense = r.last<PointCloud>("dense_cloud");
  ASSERT_TRUE(mesh);
  ASSERT_TRUE(dense);
  const double truth = 2 * kPi * 0.5 * 1.0;
  EXPECT_NEAR(dfg::bpa::mesh_area(mesh->vertices, mesh->triangles), truth, 0.05 * truth);
  std::vector<double> dev;
  for (const auto& p : dense->points) dev.push_back(std::abs(std::hypot(p.x, p.z - 3.0) - 0.5));
  std::sort(dev.begin(), dev.end());
  const double p99 = dev[dev.size() * 99 / 100], worst = dev.back();
  std::printf("radial deviation of %zu samples: median %.4f, p99 %.4f, max %.4f m\n", dev.size(),
              dev[dev.size() / 2], p99, worst);
  // Vertices carry 5 mm noise (p99 of |n| ~ 13 mm); faces of ~6 cm chords sag < 1 mm. A few
  // faces bridge noisy vertices across a larger chord (up to 2 rho), hence the looser max.
  EXPECT_LT(p99, 0.02) << "samples stay on the cylinder";
  EXPECT_LT(worst, 0.06);
}

TEST(Bpa, IsolatedOutlierStaysUnconnected) {
  auto cloud = plane_cloud(1000, 0.01);
  const Point3f outlier{1.0f, 0.5f, 2.0f};  // 1 m in front of the plane
  cloud.points.push_back(outlier);
  auto r = run_bpa(cloud);
  auto mesh = r.last<Mesh>("mesh");
  auto dense = r.last<PointCloud>("dense_cloud");
  ASSERT_TRUE(mesh);
  for (const auto& v : mesh->vertices) EXPECT_FALSE(v == outlier);
  EXPECT_EQ(r.counter("isolated_points"), 1);
  for (const auto& p : dense->points)
    ASSERT_GT(std::hypot(p.x - outlier.x, p.y - outlier.y, p.z - outlier.z), 0.5);
  EXPECT_NEAR(dfg::bpa::mesh_area(mesh->vertices, mesh->triangles), 2.0, 0.08);
}

TEST(Bpa, SparsePointsGiveNoFaceAndACountedDrop) {
  PointCloud c;
  c.stamp = 5;
  c.origins = {{0, 0, 0}};
  for (int i = 0; i < 10; ++i)
    c.points.push_back({static_cast<float>(i), static_cast<float>(i % 3), 4.0f + i % 2});
  auto r = run_bpa(c);  // points ~1 m apart, ball diameter 0.6 m
  EXPECT_EQ(r.outputs<PointCloud>("dense_cloud").size(), 0u);
  EXPECT_EQ(r.counter("dropped_no_faces"), 1);
}

TEST(Bpa, ExactlyPlanarInputUsesTheTwoDimensionalCase) {
  auto cloud = flat_grid_cloud();  // every z is exactly 3
  auto r = run_bpa(cloud);
  auto mesh = r.last<Mesh>("mesh");
  ASSERT_TRUE(mesh);
  EXPECT_NEAR(dfg::bpa::mesh_area(mesh->vertices, mesh->triangles), 2.0, 0.01 * 2.0);
  EXPECT_EQ(mesh->vertices.size(), cloud.points.size());
  for (const auto& v : mesh->vertices) EXPECT_EQ(v.z, 3.0f);
}

TEST(Bpa, TrianglesAreExactlyThoseWithAnEmptyBallOfRadiusRho) {
  // Brute force over all triples of a small noisy patch: a triple is a ball-pivoting triangle
  // when one of the two balls of radius rho through it holds no other point.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Point3f> pts;
  for (int i = 0; i < 45; ++i)
    pts.push_back({static_cast<float>(0.8 * u(rng)), static_cast<float>(0.8 * u(rng)),
                   static_cast<float>(0.05 * u(rng))});
  for (int i = 0; i < 5; ++i)
    pts.push_back({static_cast<float>(0.8 * u(rng)), static_cast<float>(0.8 * u(rng)),
                   static_cast<float>(0.3 + 0.4 * u(rng))});
  const double rho = 0.3;
  using V = std::array<double, 3>;
  auto P = [&](int i) { return V{pts[i].x, pts[i].y, pts[i].z}; };
  auto sub = [](V a, V b) { return V{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dot = [](V a, V b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto cross = [](V a, V b) {
    return V{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  std::set<std::array<int, 3>> expected;
  const int n = static_cast<int>(pts.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const V a = P(i), ab = sub(P(j), a), ac = sub(P(k), a), nrm = cross(ab, ac);
        const double n2 = dot(nrm, nrm);
        // circumcentre of the triangle
        V cc = cross(nrm, ab);
        const V t2 = cross(ac, nrm);
        for (int d = 0; d < 3; ++d)
          cc[d] = a[d] + (dot(ac, ac) * cc[d] + dot(ab, ab) * t2[d]) / (2 * n2);
        const double r2 = dot(sub(cc, a), sub(cc, a));
        if (r2 > rho * rho) continue;
        const double h = std::sqrt(rho * rho - r2) / std::sqrt(n2);
        for (double s : {+1.0, -1.0}) {
          const V c{cc[0] + s * h * nrm[0], cc[1] + s * h * nrm[1], cc[2] + s * h * nrm[2]};
          bool empty = true;
          for (int m = 0; m < n && empty; ++m)
            if (m != i && m != j && m != k) empty = dot(sub(P(m), c), sub(P(m), c)) >= rho * rho;
          if (empty) {
            expected.insert({i, j, k});
            break;
          }
        }
      }
  auto result = dfg::bpa::ball_pivoting_triangles(pts, {}, rho);
  std::set<std::array<int, 3>> got;
  for (std::size_t t = 0; t < result.triangles.size(); t += 3) {
    std::array<int, 3> tri{result.triangles[t], result.triangles[t + 1], result.triangles[t + 2]};
    std::sort(tri.begin(), tri.end());
    got.insert(tri);
  }
  EXPECT_GT(expected.size(), 50u);
  EXPECT_EQ(got, expected);
}

TEST(Bpa, BadInputIsCountedNeverACrash) {
  {  // empty cloud
    PointCloud c;
    auto r = run_bpa(c);
    EXPECT_EQ(r.counter("dropped_empty"), 1);
    EXPECT_EQ(r.outputs<PointCloud>("dense_cloud").size(), 0u);
  }
  {  // collinear points: a degenerate mesh
    PointCloud c;
    c.origins = {{0, 0, 0}};
    for (int i = 0; i < 50; ++i) c.points.push_back({0.02f * i, 0.01f * i, 3.0f});
    auto r = run_bpa(c);
    EXPECT_EQ(r.counter("dropped_no_faces"), 1);
    EXPECT_EQ(r.outputs<Mesh>("mesh").size(), 0u);
  }
  {  // the same point many times
    PointCloud c;
    for (int i = 0; i < 20; ++i) c.points.push_back({1, 2, 3});
    auto r = run_bpa(c);
    EXPECT_EQ(r.counter("dropped_no_faces"), 1);
  }
  {  // two points
    PointCloud c;
    c.points = {{0, 0, 3}, {0.1f, 0, 3}};
    auto r = run_bpa(c);
    EXPECT_EQ(r.counter("dropped_too_few_points"), 1);
  }
  {  // NaN and inf points among good ones, and a NaN camera centre
    auto c = plane_cloud(1000, 0.01);
    c.points[10] = {NAN, 0, 3};
    c.points[20] = {0, INFINITY, 3};
    c.points[30] = {0, 0, -NAN};
    c.origins.push_back({NAN, 0, 0});
    auto r = run_bpa(c);
    EXPECT_EQ(r.counter("dropped_nan_points"), 3);
    EXPECT_EQ(r.counter("dropped_nan_origins"), 1);
    auto mesh = r.last<Mesh>("mesh");
    ASSERT_TRUE(mesh);
    EXPECT_EQ(r.counter("isolated_points"), 0);
    auto dense = r.last<PointCloud>("dense_cloud");
    EXPECT_GT(dense->points.size(), 997u + 700u);
    for (const auto& p : dense->points)
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  }
}

TEST(Bpa, SampleCapKeepsHugeMeshesBounded) {
  auto r = run_bpa(plane_cloud(1000, 0.01), {{"spacing", 0.005}, {"max_samples", 5000}});
  auto dense = r.last<PointCloud>("dense_cloud");
  ASSERT_TRUE(dense);
  EXPECT_LE(dense->points.size(), 1000u + 5000u);
  EXPECT_GT(dense->points.size(), 1000u + 4500u);
  EXPECT_EQ(r.counter("samples_capped"), 1);
}

TEST(Bpa, WritesPlyFilesMeshLabCanRead) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dfg_bpa_ply_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto cloud = plane_cloud(300, 0.01);
  auto r = run_bpa(cloud, {{"ply_dir", dir.string()}});
  auto mesh = r.last<Mesh>("mesh");
  auto dense = r.last<PointCloud>("dense_cloud");
  ASSERT_TRUE(mesh && dense);
  auto header = [](const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::string line, all;
    while (std::getline(f, line) && line != "end_header") all += line + "\n";
    return all;
  };
  const auto base = dir / ("bpa_" + std::to_string(cloud.stamp));
  const std::string mh = header(base.string() + "_mesh.ply");
  EXPECT_NE(mh.find("element vertex " + std::to_string(mesh->vertices.size()) + "\n"),
            std::string::npos)
      << mh;
  EXPECT_NE(mh.find("element face " + std::to_string(mesh->triangles.size() / 3) + "\n"),
            std::string::npos)
      << mh;
  const auto size = std::filesystem::file_size(base.string() + "_mesh.ply");
  EXPECT_EQ(size, mh.size() + std::string("end_header\n").size() + 12 * mesh->vertices.size() +
                      13 * (mesh->triangles.size() / 3));
  const std::string ch = header(base.string() + "_cloud.ply");
  EXPECT_NE(ch.find("element vertex " + std::to_string(dense->points.size()) + "\n"),
            std::string::npos);
  EXPECT_EQ(ch.find("element face"), std::string::npos);
  std::filesystem::remove_all(dir);

  auto bad = run_bpa(cloud, {{"ply_dir", "/nonexistent/dir"}});
  EXPECT_EQ(bad.counter("ply_write_failed"), 2);
  EXPECT_EQ(bad.outputs<PointCloud>("dense_cloud").size(), 1u);  // still published
}

TEST(Bpa, PluginRegistersTheNodeType) {
  const char* dir = std::getenv("DFG_PLUGIN_PATH");  // set by ctest
  if (!dir) GTEST_SKIP() << "DFG_PLUGIN_PATH not set (run through ctest)";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(std::string(dir) + "/libdfg_bpa.so"));
  const auto* t = catalog.find("bpa");
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->contract.find_input("cloud"), nullptr);
  EXPECT_NE(t->contract.find_output("dense_cloud"), nullptr);
  EXPECT_NE(t->contract.find_output("mesh"), nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
}

// Run-to-run reproducibility: CGAL's facet order varies between processes for the same points,
// and the sampler draws in triangle order, so the mesher hands out triangles in one canonical
// order (each starting at its smallest index, then sorted). Two live runs of the same flight
// differ otherwise (seen with `dfg bag diff` on two recordings).
TEST(Bpa, TrianglesComeInCanonicalOrder) {
  const auto cloud = cylinder_cloud(1000, 0.005);
  const auto r = dfg::bpa::ball_pivoting_triangles(cloud.points, cloud.origins, 0.3);
  ASSERT_GT(r.triangles.size(), 300u);
  std::array<std::int32_t, 3> prev{-1, -1, -1};
  for (std::size_t t = 0; t + 2 < r.triangles.size(); t += 3) {
    const std::array<std::int32_t, 3> x{r.triangles[t], r.triangles[t + 1], r.triangles[t + 2]};
    EXPECT_LT(x[0], x[1]);
    EXPECT_LT(x[0], x[2]);
    EXPECT_LT(prev, x) << "triangle " << t / 3;
    prev = x;
  }
}
