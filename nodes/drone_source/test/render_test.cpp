// Rendering: projection, distortion, axis conventions and depth checked against OpenCV's
// independent camera model (cv::projectPoints / cv::undistortPoints) and known geometry.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dfg/testing.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "drone_source.hpp"
#include "test_util.hpp"

using dfg::msg::Image;
using dfg::testing::NodeRunner;
using namespace dfg::drone_source::test;

namespace {

NodeRunner runner(const std::string& scene_text, const std::string& name,
                  dfg::Value::Map extra = {}) {
  dfg::Value::Map p{{"scene", write_temp(name, scene_text)},
                    {"noise_std", 0.0},
                    {"publish_depth", true},
                    {"turbulence_velocity", 0.0},
                    {"turbulence_yaw_rate", 0.0},
                    {"encoding", "gray"}};
  for (auto& [k, v] : extra) p[k] = v;
  return NodeRunner::of<dfg::drone_source::DroneSource>(p);
}

cv::Mat K_of(const dfg::msg::CameraModel& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}
cv::Mat D_of(const dfg::msg::CameraModel& c) {
  return (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
}

cv::Point2d project_cv(const dfg::msg::CameraModel& c, cv::Point3d Xc) {
  std::vector<cv::Point3d> in{Xc};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K_of(c), D_of(c), out);
  return out[0];
}

// Undistorted normalized coordinates of every pixel, by OpenCV.
std::vector<cv::Point2d> undistort_all(const dfg::msg::CameraModel& c) {
  std::vector<cv::Point2d> px, out;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) px.emplace_back(u, v);
  cv::undistortPoints(px, out, K_of(c), D_of(c), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-12));
  return out;
}

cv::Mat gray_of(const Image& im) {
  return cv::Mat(im.height, im.width, CV_8UC1, const_cast<std::uint8_t*>(im.data.data()),
                 static_cast<std::size_t>(im.step))
      .clone();
}
const float* depth_of(const Image& d) { return reinterpret_cast<const float*>(d.data.data()); }

cv::Point2d dark_centroid(const Image& im, int threshold) {
  double su = 0, sv = 0, n = 0;
  for (int v = 0; v < im.height; ++v)
    for (int u = 0; u < im.width; ++u)
      if (im.data[static_cast<std::size_t>(v) * im.step + u] < threshold) su += u, sv += v, n += 1;
  EXPECT_GT(n, 20) << "marker not visible";
  return {su / n, sv / n};
}

const char* kMarkerScene = R"(
scene: marker
drone: {position: [0, 0, 1.0], yaw_deg: 0}
light: {ambient: 1.0}
objects:
  - {name: board, type: wall, position: [3, 0, 0], yaw_deg: 90, size: [2, 2],
     texture: {kind: flat, color: [200, 200, 200]}}
  - name: marker
    type: wall
    position: [2.99, 1.0, 1.4]
    yaw_deg: 90
    size: [0.4, 0.4]
    texture: {kind: marker, color: [255, 255, 255], color2: [0, 0, 0], scale: 0.4, radius: 0.1}
)";

}  // namespace

TEST(Render, MarkerOnAPlaneProjectsWhereOpenCvSays) {
  auto r = runner(kMarkerScene, "marker.yaml");
  r.advance_to(0);
  auto img = r.last<Image>("image");
  ASSERT_TRUE(img);
  ASSERT_EQ(img->width, 640);
  ASSERT_EQ(img->height, 360);
  ASSERT_TRUE(img->camera.distorted());
  // the marker's centre (S: 2.99, 1.0, 1.6) seen from the camera at (0, 0, 1) looking along +x:
  // C = (x right, y down, z forward) = (-y_S, -(z_S - 1), x_S)
  cv::Point2d expected = project_cv(img->camera, {-1.0, -0.6, 2.99});
  cv::Point2d got = dark_centroid(*img, 100);
  EXPECT_NEAR(got.x, expected.x, 0.35);
  EXPECT_NEAR(got.y, expected.y, 0.35);
  // left and up in the world is left and up in the image
  EXPECT_LT(got.x, img->camera.cx - 100);
  EXPECT_LT(got.y, img->camera.cy - 50);
  // the ground truth at start is the identity (W = the camera frame at start-up)
  auto gt = r.last<dfg::msg::Pose>("ground_truth");
  ASSERT_TRUE(gt);
  for (int i = 0; i < 9; ++i)
    EXPECT_NEAR(gt->T.R[static_cast<std::size_t>(i)], (i % 4 == 0) ? 1.0 : 0.0, 1e-12);
  EXPECT_NEAR(gt->T.t.x, 0, 1e-12);
  EXPECT_NEAR(gt->T.t.z, 0, 1e-12);
}

TEST(Render, TurnedDroneSeesATurnedMarkerAtItsProjection) {
  // drone yawed by 30 deg; marker 3 m ahead, 0.5 m left, 0.4 m up in the drone's heading frame
  const double yaw = 30.0 * M_PI / 180;
  auto Rz = R3::rz(yaw);
  double rel[3] = {3.0, 0.5, 0.4}, off[3];
  Rz.apply(rel, off);
  const double px = 1.0 + off[0], py = -2.0 + off[1], pz = 1.2 + off[2];
  char scene[1024];
  std::snprintf(scene, sizeof scene, R"(
drone: {position: [1.0, -2.0, 1.2], yaw_deg: 30}
light: {ambient: 1.0}
objects:
  - name: marker
    type: wall
    position: [%.9f, %.9f, %.9f]
    yaw_deg: 120
    size: [0.4, 0.4]
    texture: {kind: marker, color: [255, 255, 255], color2: [0, 0, 0], scale: 0.4, radius: 0.1}
)",
                px, py, pz - 0.2);
  auto r = runner(scene, "marker_yaw.yaml");
  r.advance_to(0);
  auto img = r.last<Image>("image");
  ASSERT_TRUE(img);
  cv::Point2d expected = project_cv(img->camera, {-0.5, -0.4, 3.0});
  cv::Point2d got = dark_centroid(*img, 100);
  EXPECT_NEAR(got.x, expected.x, 0.35);
  EXPECT_NEAR(got.y, expected.y, 0.35);
}

TEST(Render, DepthOfAFrontoParallelPlaneIsItsDistance) {
  auto r = runner(kMarkerScene, "marker_depth.yaml");
  r.advance_to(0);
  auto d = r.last<Image>("depth");
  ASSERT_TRUE(d);
  ASSERT_EQ(d->encoding, Image::Encoding::kDepth32F);
  const auto n = undistort_all(d->camera);
  const float* z = depth_of(*d);
  int on = 0, off = 0;
  for (int v = 0; v < d->height; ++v)
    for (int u = 0; u < d->width; ++u) {
      const auto& q = n[static_cast<std::size_t>(v) * d->width + u];
      double zz = z[static_cast<std::size_t>(v) * d->width + u];
      // the board spans |x|, |y| <= 1/3 at 3 m; the marker (x -0.401..-0.268, y -0.268..-0.134)
      // is 1 cm nearer
      bool in_marker = q.x > -0.41 && q.x < -0.26 && q.y > -0.28 && q.y < -0.12;
      if (in_marker) continue;
      if (std::abs(q.x) < 0.32 && std::abs(q.y) < 0.32) {
        ASSERT_NEAR(zz, 3.0, 1e-4) << "pixel " << u << "," << v;
        ++on;
      } else if (std::abs(q.x) > 0.345 || std::abs(q.y) > 0.345) {
        ASSERT_EQ(zz, 0.0) << "pixel " << u << "," << v << " should see nothing";
        ++off;
      }
    }
  EXPECT_GT(on, 50000);
  EXPECT_GT(off, 50000);
}

TEST(Render, DepthOfTheGroundPlaneFollowsTheCameraHeight) {
  const char* scene = R"(
drone: {position: [0, 0, 1.5], yaw_deg: -40}
objects:
  - {name: ground, type: ground, texture: {kind: checker, scale: 1}}
)";
  auto r = runner(scene, "ground.yaml");
  r.advance_to(0);
  auto d = r.last<Image>("depth");
  ASSERT_TRUE(d);
  const auto n = undistort_all(d->camera);
  const float* z = depth_of(*d);
  int checked = 0;
  for (int v = 0; v < d->height; v += 3)
    for (int u = 0; u < d->width; u += 3) {
      const auto& q = n[static_cast<std::size_t>(v) * d->width + u];
      double zz = z[static_cast<std::size_t>(v) * d->width + u];
      if (q.y > 0.02) {  // below the horizon: the ground at 1.5 m below, Z = 1.5 / y
        ASSERT_NEAR(zz, 1.5 / q.y, 2e-4 * zz + 1e-4) << u << "," << v;
        ++checked;
      } else if (q.y < -0.002) {
        ASSERT_EQ(zz, 0.0);
      }
    }
  EXPECT_GT(checked, 5000);
}

TEST(Render, DepthOfACylinderAndATurnedBoxMatchesTextbookIntersections) {
  // a cylinder (axis z through (4, 0.7), r = 0.5, z in [-1, 2]) and a box turned by 30 deg
  // (centre (6, -1.5, 1), half sizes 0.4 0.6 0.5); expected depths by the test's own ray casts
  const char* scene = R"(
drone: {position: [0, 0, 1.0]}
objects:
  - {name: c, type: cylinder, position: [4, 0.7, -1], radius: 0.5, height: 3}
  - {name: b, type: box, position: [6, -1.5, 0.5], size: [0.8, 1.2, 1.0], yaw_deg: 30}
)";
  auto r = runner(scene, "solids.yaml");
  r.advance_to(0);
  auto d = r.last<Image>("depth");
  ASSERT_TRUE(d);
  const auto n = undistort_all(d->camera);
  const float* z = depth_of(*d);
  const double cy = std::cos(M_PI / 6), sy = std::sin(M_PI / 6);
  int hits_c = 0, hits_b = 0, misses = 0;
  for (int v = 0; v < d->height; v += 2)
    for (int u = 0; u < d->width; u += 2) {
      const auto& q = n[static_cast<std::size_t>(v) * d->width + u];
      // ray in S from (0, 0, 1): forward = z_C, left = -x_C, up = -y_C; t = z-depth
      const double dx = 1.0, dy = -q.x, dz = -q.y;
      double best = 0;
      // cylinder side: (t dx - 4)^2 + (t dy - 0.7)^2 = 0.25
      double A = dx * dx + dy * dy, B = -2 * (4 * dx + 0.7 * dy), C = 16 + 0.49 - 0.25;
      double disc = B * B - 4 * A * C;
      // silhouettes (within 1 cm of the surface's outline) may go either way at pixel resolution
      const double delta = std::abs(dx * 0.7 - dy * 4) / std::sqrt(A);  // ray-axis distance
      bool near_edge = std::abs(delta - 0.5) < 0.01;
      if (disc >= 0) {
        double t = (-B - std::sqrt(disc)) / (2 * A);
        double zz = 1 + t * dz;
        if (zz >= -1 && zz <= 2) best = t;
        near_edge = near_edge || std::abs(zz - 2) < 0.01;
      }
      // box: slabs in its frame (x' = R^T (p - c))
      auto to_box = [&](double px, double py, double pz, double& bx, double& by, double& bz) {
        bx = cy * (px - 6) + sy * (py + 1.5);
        by = -sy * (px - 6) + cy * (py + 1.5);
        bz = pz - 1.0;
      };
      double ox, oy, oz, ex, ey, ez;
      to_box(0, 0, 1, ox, oy, oz);
      to_box(dx, dy, 1 + dz, ex, ey, ez);
      ex -= ox, ey -= oy, ez -= oz;
      double h[3] = {0.4, 0.6, 0.5}, o[3] = {ox, oy, oz}, e[3] = {ex, ey, ez}, t0 = 0, t1 = 1e9;
      for (int k = 0; k < 3; ++k) {
        double a = (-h[k] - o[k]) / e[k], b = (h[k] - o[k]) / e[k];
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
      }
      bool box_edge = t1 > t0 - 0.01 && t1 < t0 + 0.01;
      if (t1 >= t0 && (best == 0 || t0 < best)) best = t0;
      if (near_edge || box_edge) continue;  // a pixel off the silhouette either way is fine
      double got = z[static_cast<std::size_t>(v) * d->width + u];
      if (best > 0) {
        ASSERT_NEAR(got, best, 1e-3 * best) << u << "," << v;
        (best < 5 ? hits_c : hits_b)++;
      } else {
        ASSERT_EQ(got, 0.0) << u << "," << v;
        ++misses;
      }
    }
  EXPECT_GT(hits_c, 1000);
  EXPECT_GT(hits_b, 500);
  EXPECT_GT(misses, 10000);
}

TEST(Render, ColourChannelsAreBgrAndSensorNoiseHasTheConfiguredSpread) {
  const char* scene = R"(
drone: {position: [0, 0, 1.0]}
light: {ambient: 1.0}
objects:
  - {name: board, type: wall, position: [2, 0, -1], yaw_deg: 90, size: [8, 4],
     texture: {kind: flat, color: [220, 40, 10]}}
)";
  auto rc = runner(scene, "red.yaml", {{"encoding", "bgr"}});
  rc.advance_to(0);
  auto c = rc.last<Image>("image");
  ASSERT_EQ(c->encoding, Image::Encoding::kBgr8);
  std::size_t mid = (static_cast<std::size_t>(180) * 640 + 320) * 3;
  EXPECT_EQ(c->data[mid + 0], 10);   // B
  EXPECT_EQ(c->data[mid + 1], 40);   // G
  EXPECT_EQ(c->data[mid + 2], 220);  // R

  auto rn = runner(scene, "noisy.yaml", {{"noise_std", 4.0}});
  rn.advance_to(0);
  auto g = rn.last<Image>("image");
  double s = 0, s2 = 0, n = 0;
  for (int v = 60; v < 300; ++v)
    for (int u = 100; u < 540; ++u) {
      double x = g->data[static_cast<std::size_t>(v) * g->step + u];
      s += x, s2 += x * x, n += 1;
    }
  double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.299 * 220 + 0.587 * 40 + 0.114 * 10, 0.3);
  EXPECT_NEAR(sd, 4.0, 0.25);
}

TEST(Render, TextureDetailOrdersLikeTable64) {
  // FAST corners on each obstacle seen from 2 m: print-like > person > weak (flat with letters)
  auto corners = [](const std::string& obj, const std::string& name) {
    std::string scene = "drone: {position: [0, 0, 1.0]}\nobjects:\n" + obj;
    auto r = runner(scene, name, {{"noise_std", 2.0}});
    r.advance_to(0);
    cv::Mat g = gray_of(*r.last<Image>("image"));
    if (const char* dump = std::getenv("DRONE_SOURCE_DUMP"))
      cv::imwrite(std::string(dump) + "/" + name + ".png", g);
    std::vector<cv::KeyPoint> kp;
    cv::FAST(g, kp, 20, true);
    return kp.size();
  };
  auto rich = corners(
      "  - {name: p, type: cylinder, position: [2.3, 0, 0], radius: 0.3, radius_top: 0.15, height: "
      "1.8, texture: {kind: rich}}\n",
      "t_rich.yaml");
  auto weak = corners(
      "  - {name: p, type: cylinder, position: [2.3, 0, 0], radius: 0.3, radius_top: 0.15, height: "
      "1.8, texture: {kind: weak, color: [236, 110, 30], text: AIR}}\n",
      "t_weak.yaml");
  auto person = corners("  - {name: p, type: person, position: [2.1, 0, -0.4], yaw_deg: 180}\n",
                        "t_person.yaml");
  auto frame = corners("  - {name: p, type: frame, position: [2.5, 0, 0], size: [1.2, 1.4, 2.0]}\n",
                       "t_frame.yaml");
  std::printf("FAST corners at 2 m: rich %zu, person %zu, weak %zu, wiry frame %zu\n", rich, person,
              weak, frame);
  EXPECT_GT(rich, 5 * weak);
  EXPECT_GT(rich, person);
  EXPECT_GT(person, weak);
  EXPECT_GT(weak, 0u);
}

TEST(Render, ShippedScenesRenderFromTheStart) {
  // every scene file renders; DRONE_SOURCE_DUMP=<folder> writes the first frames for a look
  for (const char* name : {"pylons", "emerging_obstacle", "assisted_textured_pylon",
                           "assisted_weak_pylon", "assisted_person", "assisted_wiry_frame"}) {
    auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
        {{"scene", repo_dir() + "/graphs/scenes/" + name + ".yaml"}, {"fps", 1.0}});
    r.advance_to(dfg::from_seconds(9.0));
    auto img = r.last<Image>("image");
    ASSERT_TRUE(img && img->consistent()) << name;
    cv::Mat bgr(img->height, img->width, CV_8UC3, const_cast<std::uint8_t*>(img->data.data()));
    cv::Scalar mean, sd;
    cv::meanStdDev(bgr, mean, sd);
    EXPECT_GT(sd[0] + sd[1] + sd[2], 15.0) << name << ": a view with something in it";
    if (const char* dump = std::getenv("DRONE_SOURCE_DUMP"))
      cv::imwrite(std::string(dump) + "/" + name + ".png", bgr);
  }
}

TEST(Render, EmergingObstacleAppearsAtItsTime) {
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
      {{"scene", repo_dir() + "/graphs/scenes/emerging_obstacle.yaml"},
       {"publish_depth", true},
       {"fps", 10.0},
       {"turbulence_velocity", 0.0},
       {"turbulence_yaw_rate", 0.0}});
  r.advance_to(dfg::from_seconds(9.0));
  auto depth = r.outputs<Image>("depth");
  ASSERT_GE(depth.size(), 90u);
  auto centre = [](const Image& d) {
    return depth_of(d)[static_cast<std::size_t>(180) * d.width + 320];
  };
  for (const auto& d : depth) {
    double t = dfg::to_seconds(d->stamp);
    if (t < 7.95) {
      EXPECT_GT(centre(*d), 4.0) << t;  // the back wall, 7 m away
    } else if (t > 8.05) {
      EXPECT_NEAR(centre(*d), 1.75, 1e-3) << t;  // the box's face
    }
  }
  auto truth = r.outputs<dfg::msg::GroundTruthState>("truth_state");
  for (const auto& g : truth) {
    double t = dfg::to_seconds(g->stamp);
    if (t < 7.99) {
      EXPECT_NE(g->nearest_obstacle, "obstacle");
    } else if (t > 8.0) {
      EXPECT_EQ(g->nearest_obstacle, "obstacle");
      EXPECT_NEAR(g->nearest_distance, 1.75 - 0.25, 1e-6);
    }
  }
}
