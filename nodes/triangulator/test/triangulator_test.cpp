// The triangulator on synthetic cameras and points with known truth: error statistics under
// pixel noise against first-order theory, each rejection filter on points made to fail it,
// and bad input.
#include <gtest/gtest.h>

#include <cstdlib>

#include <Eigen/Geometry>
#include <cstring>
#include <random>

#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "triangulator.hpp"

using dfg::msg::Features;
using dfg::msg::KeyImage;
using dfg::msg::Matches;
using dfg::msg::PointCloud;
using dfg::msg::RelativePose;
using dfg::testing::NodeRunner;
using dfg::triangulator::Triangulator;
using Eigen::Vector3d;

namespace {

constexpr double kFx = 458.654, kFy = 457.296, kCx = 367.215, kCy = 248.375;
constexpr int kW = 752, kH = 480;

struct Cameras {
  Eigen::Matrix3d R1, R2;  // camera -> world
  Vector3d C1, C2;         // centres in world
};

/// Camera 1 somewhere in the world, turned; camera 2 `baseline_c1` away (in camera 1's axes),
/// turned by `yaw_deg` about camera 1's y axis.
Cameras cameras(const Vector3d& baseline_c1 = {0.3, 0, 0}, double yaw_deg = 0) {
  Cameras c;
  c.R1 = Eigen::AngleAxisd(0.3, Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  c.C1 = {1.0, -2.0, 0.5};
  c.R2 = c.R1 * Eigen::AngleAxisd(yaw_deg * M_PI / 180, Vector3d::UnitY()).toRotationMatrix();
  c.C2 = c.C1 + c.R1 * baseline_c1;
  return c;
}

dfg::msg::Pose pose(const Eigen::Matrix3d& R, const Vector3d& C) {
  dfg::msg::Pose p;
  for (int i = 0; i < 9; ++i) p.T.R[static_cast<std::size_t>(i)] = R(i / 3, i % 3);
  p.T.t = {C.x(), C.y(), C.z()};
  return p;
}

Eigen::Vector2d pixel(const Vector3d& Xc) {
  return {kFx * Xc.x() / Xc.z() + kCx, kFy * Xc.y() / Xc.z() + kCy};
}

struct Scene {
  Cameras cams;
  std::vector<Vector3d> world;  // true points
  std::shared_ptr<RelativePose> rp;
  std::shared_ptr<Features> f1, f2;
};

/// Points given in camera 1's frame; their exact projections (plus gaussian noise) as matches.
/// (Projection uses u = f x / z + c even for z < 0: the mirrored pixel of a point behind.)
Scene scene(const std::vector<Vector3d>& X_c1, double noise_px = 0, const Cameras& cams = cameras(),
            unsigned seed = 1) {
  Scene s;
  s.cams = cams;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, noise_px > 0 ? noise_px : 1);
  auto key = [](const dfg::msg::Pose& p, dfg::Nanos stamp) {
    auto k = std::make_shared<KeyImage>();
    k->stamp = stamp;
    k->pose = p;
    auto& c = k->image.camera;
    c.width = kW;
    c.height = kH;
    c.fx = kFx;
    c.fy = kFy;
    c.cx = kCx;
    c.cy = kCy;
    return k;
  };
  s.f1 = std::make_shared<Features>();
  s.f2 = std::make_shared<Features>();
  s.f1->key_image = key(pose(cams.R1, cams.C1), 100);
  s.f2->key_image = key(pose(cams.R2, cams.C2), 200);
  auto m = std::make_shared<Matches>();
  m->stamp = 200;
  for (const Vector3d& X : X_c1) {
    const Vector3d Xw = cams.R1 * X + cams.C1;
    const Vector3d X2 = cams.R2.transpose() * (Xw - cams.C2);
    Eigen::Vector2d a = pixel(X), b = pixel(X2);
    if (noise_px > 0) {
      a += Eigen::Vector2d(noise(rng), noise(rng));
      b += Eigen::Vector2d(noise(rng), noise(rng));
    }
    const int i = static_cast<int>(s.f1->keypoints.size());
    s.f1->keypoints.push_back({static_cast<float>(a.x()), static_cast<float>(a.y())});
    s.f2->keypoints.push_back({static_cast<float>(b.x()), static_cast<float>(b.y())});
    m->matches.push_back({i, i, 0});
    s.world.push_back(Xw);
  }
  m->first = s.f1;
  m->second = s.f2;
  s.rp = std::make_shared<RelativePose>();
  s.rp->stamp = 200;
  s.rp->first = s.f1->key_image->pose;
  s.rp->second = s.rp->second_prior = s.f2->key_image->pose;
  s.rp->refined = true;
  s.rp->inlier_mask.assign(m->matches.size(), 1);
  s.rp->inliers = static_cast<int>(m->matches.size());
  s.rp->matches = m;
  return s;
}

std::shared_ptr<const PointCloud> run(NodeRunner& r,
                                      const std::shared_ptr<const RelativePose>& rp) {
  r.clear_outputs();
  r.push("relative_pose", rp);
  r.step();
  return r.last<PointCloud>("cloud");
}

/// Random points in camera 1's view, depth in [z0, z1], inside both images. (With B = 0.3 m
/// the rays of a point at the image border meet at about B cos^2(39 deg) / Z: 2 deg at 5 m, so
/// tests of the other filters stay within 4 m.)
std::vector<Vector3d> points_in_view(int n, double z0, double z1, const Cameras& cams,
                                     unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(20, kW - 20), v(20, kH - 20), z(z0, z1);
  std::vector<Vector3d> out;
  while (static_cast<int>(out.size()) < n) {
    const double d = z(rng);
    const Vector3d X((u(rng) - kCx) / kFx * d, (v(rng) - kCy) / kFy * d, d);
    const Vector3d X2 = cams.R2.transpose() * (cams.R1 * X + cams.C1 - cams.C2);
    const Eigen::Vector2d b = pixel(X2);
    if (X2.z() > 0 && b.x() > 20 && b.x() < kW - 20 && b.y() > 20 && b.y() < kH - 20)
      out.push_back(X);
  }
  return out;
}

double angle_deg(const Vector3d& X, const Vector3d& c1, const Vector3d& c2) {
  const Vector3d a = X - c1, b = X - c2;
  return std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)) * 180 / M_PI;
}

}  // namespace

TEST(Triangulator, ExactMatchesGiveTheTruePointsInTheWorldFrame) {
  const Cameras cams = cameras({0.3, 0.05, 0.1}, 6.0);
  Scene s = scene(points_in_view(500, 1.0, 8.0, cams), 0.0, cams);
  auto r = NodeRunner::of<Triangulator>({{"min_angle_deg", 0.0}});
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  ASSERT_EQ(cloud->points.size(), 500u);
  EXPECT_EQ(cloud->stamp, 200);
  EXPECT_EQ(cloud->frame_id, "world");
  ASSERT_EQ(cloud->origins.size(), 2u);
  EXPECT_NEAR(cloud->origins[0].x, cams.C1.x(), 1e-12);
  EXPECT_NEAR(cloud->origins[1].z, cams.C2.z(), 1e-12);
  double worst = 0;
  for (std::size_t i = 0; i < 500; ++i) {
    const auto& p = cloud->points[i];
    worst = std::max(worst, (Vector3d(p.x, p.y, p.z) - s.world[i]).norm());
  }
  // keypoints are float pixels (~3e-5 px at 752): at 8 m and 0.3 m baseline that is ~1e-3 m depth
  EXPECT_LT(worst, 2e-3);
  EXPECT_EQ(r.counter("points"), 500);
}

TEST(Triangulator, ErrorStatisticsUnderPixelNoiseMatchFirstOrderTheory) {
  // Sideways stereo (B = 0.3 m, parallel axes), 0.5 px gaussian noise in both images: depth
  // error ~ Z^2 / (f B) * sigma_disparity with sigma_disparity = sqrt(2) * 0.5 px; the vertical
  // direction Y/Z is seen by both rows: its error ~ 0.5 px / sqrt(2) / f (two rays averaged).
  const double sigma = 0.5, B = 0.3;
  const Cameras cams = cameras({B, 0, 0}, 0.0);
  const auto X = points_in_view(4000, 2.0, 6.0, cams);
  Scene s = scene(X, sigma, cams, 11);
  auto r = NodeRunner::of<Triangulator>({{"min_angle_deg", 0.0}, {"max_reprojection_px", 100.0}});
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  ASSERT_EQ(cloud->points.size(), X.size());
  double sz = 0, bz = 0, sx = 0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    const auto& p = cloud->points[i];
    const Vector3d e = cams.R1.transpose() * (Vector3d(p.x, p.y, p.z) - s.world[i]);  // in camera 1
    const double Z = X[i].z();
    const double depth_sigma = Z * Z / (kFx * B) * std::sqrt(2.0) * sigma;
    sz += (e.z() / depth_sigma) * (e.z() / depth_sigma);
    bz += e.z() / depth_sigma;
    const Vector3d est = cams.R1.transpose() * (Vector3d(p.x, p.y, p.z) - cams.C1);
    const double dir_err = est.y() / est.z() - X[i].y() / X[i].z();
    const double dir_sigma = sigma / std::sqrt(2.0) / kFy;
    sx += (dir_err / dir_sigma) * (dir_err / dir_sigma);
  }
  const double n = static_cast<double>(X.size());
  const double rms_z = std::sqrt(sz / n), mean_z = bz / n, rms_y = std::sqrt(sx / n);
  std::printf(
      "normalized depth error: rms %.3f, mean %.3f; normalized vertical direction error rms %.3f\n",
      rms_z, mean_z, rms_y);
  EXPECT_NEAR(rms_z, 1.0, 0.1);
  EXPECT_NEAR(mean_z, 0.0, 0.1);
  EXPECT_NEAR(rms_y, 1.0, 0.1);
  // and the default 2 px reprojection bound keeps practically all of them at this noise
  auto r2 = NodeRunner::of<Triangulator>({{"min_angle_deg", 0.0}});
  auto kept = run(r2, s.rp);
  ASSERT_TRUE(kept);
  EXPECT_GE(kept->points.size(), static_cast<std::size_t>(0.995 * n));
}

TEST(Triangulator, AngleFilterRejectsExactlyTheNarrowRays) {
  // points straight ahead from 1 to 40 m: with B = 0.3 m the rays meet at 2 deg near 8.6 m
  const Cameras cams = cameras({0.3, 0, 0}, 0.0);
  std::vector<Vector3d> X;
  for (double z = 1.0; z <= 40.0; z *= 1.07) X.push_back({0.15 + 0.02 * z, -0.1, z});
  Scene s = scene(X, 0.0, cams);
  int narrow = 0;
  for (const auto& w : s.world) {
    const double a = angle_deg(w, cams.C1, cams.C2);
    ASSERT_GT(std::abs(a - 2.0), 0.01) << "no point on the border";
    narrow += a < 2.0;
  }
  ASSERT_GT(narrow, 10);
  ASSERT_LT(narrow, static_cast<int>(X.size()) - 10);
  auto r = NodeRunner::of<Triangulator>();
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  EXPECT_EQ(static_cast<int>(cloud->points.size()), static_cast<int>(X.size()) - narrow);
  EXPECT_EQ(r.counter("rejected_angle"), narrow);
  for (const auto& p : cloud->points)
    EXPECT_GE(angle_deg({p.x, p.y, p.z}, cams.C1, cams.C2), 2.0 - 1e-3);
}

TEST(Triangulator, CheiralityFilterRejectsPointsBehindTheCameras) {
  const Cameras cams = cameras({0.3, 0, 0}, 0.0);
  auto X = points_in_view(60, 1.5, 4.0, cams);
  // behind both cameras, still "seen" at a mirrored pixel inside both images
  for (int i = 0; i < 25; ++i) X.push_back({0.4 + 0.05 * i, -0.3 + 0.02 * i, -2.0 - 0.1 * i});
  Scene s = scene(X, 0.0, cams);
  for (std::size_t i = 60; i < X.size(); ++i) {
    const auto& k1 = s.f1->keypoints[i];
    const auto& k2 = s.f2->keypoints[i];
    ASSERT_TRUE(k1.x > 0 && k1.x < kW && k1.y > 0 && k1.y < kH && k2.x > 0 && k2.x < kW &&
                k2.y > 0 && k2.y < kH);
  }
  auto r = NodeRunner::of<Triangulator>();
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->points.size(), 60u);
  EXPECT_EQ(r.counter("rejected_behind"), 25);
}

TEST(Triangulator, PointsThatDoNotProjectIntoBothImagesAreRejected) {
  const Cameras cams = cameras({0.3, 0, 0}, 0.0);
  auto X = points_in_view(40, 1.5, 4.0, cams);
  // in front of both cameras but left of image 1 (u < 0) or below image 2 (v >= 480)
  for (int i = 0; i < 10; ++i) X.push_back({-3.3 + 0.01 * i, 0.1 * i, 4.0});
  for (int i = 0; i < 7; ++i) X.push_back({0.2 * i, 2.4 + 0.02 * i, 4.0});
  Scene s = scene(X, 0.0, cams);
  for (std::size_t i = 40; i < X.size(); ++i) {
    const auto& k1 = s.f1->keypoints[i];
    const auto& k2 = s.f2->keypoints[i];
    ASSERT_FALSE(k1.x >= 0 && k1.x < kW && k1.y >= 0 && k1.y < kH && k2.x >= 0 && k2.x < kW &&
                 k2.y >= 0 && k2.y < kH);
  }
  auto r = NodeRunner::of<Triangulator>();
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->points.size(), 40u);
  EXPECT_EQ(r.counter("rejected_outside"), 17);
}

TEST(Triangulator, ReprojectionFilterRejectsMatchesOffTheirEpipolarLine) {
  const Cameras cams = cameras({0.3, 0, 0}, 0.0);
  const auto X = points_in_view(200, 1.5, 4.0, cams);
  Scene s = scene(X, 0.3, cams, 5);
  // a sideways baseline: epipolar lines are rows, so a vertical shift in image 2 cannot be
  // explained by any point: 6 px leaves about 3 px in each image
  for (std::size_t i = 0; i < 200; i += 4) s.f2->keypoints[i].y += 6.0f;
  auto r = NodeRunner::of<Triangulator>();
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  EXPECT_EQ(r.counter("rejected_reprojection"), 50);
  EXPECT_EQ(cloud->points.size(), 150u);
  // a looser bound keeps them
  auto loose = NodeRunner::of<Triangulator>({{"max_reprojection_px", 4.0}});
  EXPECT_EQ(run(loose, s.rp)->points.size(), 200u);
}

TEST(Triangulator, RangeFilterIsOptional) {
  const Cameras cams = cameras({0.3, 0, 0}, 0.0);
  const auto X = points_in_view(300, 2.0, 8.0, cams, 9);
  Scene s = scene(X, 0.0, cams);
  int far = 0;
  for (const auto& w : s.world) far += std::min((w - cams.C1).norm(), (w - cams.C2).norm()) > 5.0;
  auto r = NodeRunner::of<Triangulator>({{"max_range", 5.0}, {"min_angle_deg", 0.0}});
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  EXPECT_GT(far, 50);
  EXPECT_EQ(r.counter("rejected_range"), far);
  EXPECT_EQ(static_cast<int>(cloud->points.size()), 300 - far);
  auto unlimited = NodeRunner::of<Triangulator>({{"min_angle_deg", 0.0}});
  EXPECT_EQ(run(unlimited, s.rp)->points.size(), 300u);
}

TEST(Triangulator, OnlyInlierMatchesAreTriangulated) {
  const Cameras cams = cameras({0.3, 0, 0}, 0.0);
  Scene s = scene(points_in_view(100, 1.5, 4.0, cams), 0.0, cams);
  for (std::size_t i = 0; i < 100; i += 3) s.rp->inlier_mask[i] = 0;
  auto r = NodeRunner::of<Triangulator>();
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->points.size(), 66u);
  const auto& p = cloud->points[0];  // match 1 is the first inlier
  EXPECT_LT((Vector3d(p.x, p.y, p.z) - s.world[1]).norm(), 1e-3);
  // an unrefined pose (the prior) is triangulated the same way
  s.rp->refined = false;
  EXPECT_EQ(run(r, s.rp)->points.size(), 66u);
}

TEST(Triangulator, BadInputIsDroppedAndCountedNeverACrash) {
  const Cameras cams = cameras({0.3, 0, 0}, 0.0);
  const Scene good = scene(points_in_view(50, 1.5, 4.0, cams), 0.0, cams);
  auto r = NodeRunner::of<Triangulator>();
  auto copy = [&](auto edit) {
    auto rp = std::make_shared<RelativePose>(*good.rp);
    auto m = std::make_shared<Matches>(*rp->matches);
    rp->matches = m;
    edit(*rp, *m);
    return std::shared_ptr<const RelativePose>(rp);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(run(r, copy([&](RelativePose& rp, Matches&) { rp.second.T.t.y = nan; })));
  EXPECT_FALSE(run(r, copy([&](RelativePose& rp, Matches&) { rp.first.T.R[0] = nan; })));
  EXPECT_FALSE(
      run(r, copy([&](RelativePose& rp, Matches&) { rp.first.T.R[0] = 3.0; })));  // not a rotation
  EXPECT_FALSE(
      run(r, copy([](RelativePose& rp, Matches&) { rp.second = rp.first; })));  // identical poses
  EXPECT_FALSE(run(r, copy([](RelativePose& rp, Matches& m) {
                     m.matches.clear();
                     rp.inlier_mask.clear();
                   })));
  EXPECT_FALSE(run(r, copy([](RelativePose& rp, Matches&) { rp.inlier_mask.assign(50, 0); })));
  EXPECT_FALSE(run(r, copy([](RelativePose& rp, Matches&) { rp.inlier_mask.resize(7); })));
  EXPECT_FALSE(run(r, copy([](RelativePose&, Matches& m) { m.matches[5].second = 999; })));
  EXPECT_FALSE(run(r, copy([](RelativePose& rp, Matches&) { rp.matches = nullptr; })));
  EXPECT_FALSE(run(r, copy([](RelativePose&, Matches& m) { m.first = nullptr; })));
  // a single match: triangulated if it is good, never a crash
  auto single = run(r, copy([](RelativePose& rp, Matches& m) {
                      m.matches.resize(1);
                      rp.inlier_mask.resize(1);
                    }));
  ASSERT_TRUE(single);
  EXPECT_EQ(single->points.size(), 1u);
  EXPECT_EQ(r.counter("dropped_bad_pose"), 3);
  EXPECT_EQ(r.counter("dropped_no_baseline"), 1);
  EXPECT_EQ(r.counter("dropped_no_points"), 2);
  EXPECT_EQ(r.counter("dropped_bad_input"), 4);
  EXPECT_EQ(r.counter("errors"), 0);
}

TEST(Plugin, LoadsThroughTheCatalogWithItsContract) {
  const std::string path = dfg::testing::plugin_file("triangulator");
  if (path.empty()) GTEST_SKIP() << "plugin not built or DFG_PLUGIN_PATH not set (ctest sets it)";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(path))
      << (catalog.failures().empty() ? "" : catalog.failures()[0].reason);
  const dfg::NodeType* t = catalog.find("triangulator");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
  ASSERT_NE(t->contract.find_input("relative_pose"), nullptr);
  EXPECT_EQ(t->contract.find_input("relative_pose")->type, "dfg.msg.RelativePose");
  ASSERT_NE(t->contract.find_output("cloud"), nullptr);
  EXPECT_EQ(t->contract.find_output("cloud")->type, "dfg.msg.PointCloud");
  const Cameras cams = cameras({0.3, 0, 0}, 0.0);
  Scene s = scene(points_in_view(50, 1.5, 4.0, cams), 0.0, cams);
  auto r = NodeRunner::create(catalog, "triangulator");
  auto cloud = run(r, s.rp);
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->points.size(), 50u);
}
