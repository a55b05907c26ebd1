// key_image_gate through the node harness: the baseline criterion on synthetic trajectories,
// pose interpolation, holding and dropping frames, undistortion against the pinhole model, the
// static EuRoC excerpt, and bad input.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "dfg/testing.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/vision.hpp"
#include "key_image_gate.hpp"

using dfg::from_seconds;
using dfg::Nanos;
using dfg::key_image_gate::KeyImageGate;
using dfg::msg::CameraModel;
using dfg::msg::Image;
using dfg::msg::KeyImage;
using dfg::msg::Pose;
using dfg::testing::NodeRunner;

namespace {

Pose pose_at(Nanos stamp, const Eigen::Vector3d& t,
             const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Pose p;
  p.stamp = stamp;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.T.R.data()) = R;
  p.T.t = {t.x(), t.y(), t.z()};
  return p;
}

CameraModel pinhole(int w, int h) {
  CameraModel c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = 0.8 * w;
  c.cx = w / 2.0;
  c.cy = h / 2.0;
  return c;
}

std::shared_ptr<const Image> gray_image(Nanos stamp, int w = 64, int h = 48) {
  auto img = std::make_shared<Image>();
  img->stamp = stamp;
  img->width = w;
  img->height = h;
  img->step = w;
  img->encoding = Image::Encoding::kGray8;
  img->data.assign(static_cast<std::size_t>(w * h), 128);
  img->camera = pinhole(w, h);
  return img;
}

Eigen::Matrix3d R_of(const Pose& p) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.T.R.data());
}
Eigen::Vector3d t_of(const Pose& p) { return {p.T.t.x, p.T.t.y, p.T.t.z}; }

// A constant-velocity flight: poses at 200 Hz, frames at 10 Hz, interleaved by stamp (a frame
// is pushed before the pose of the same stamp, so it waits for it). Returns the key images.
std::vector<std::shared_ptr<const KeyImage>> fly(
    NodeRunner& r, const Eigen::Vector3d& velocity, double seconds,
    const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  const Nanos pose_dt = from_seconds(0.005), frame_dt = from_seconds(0.1);
  for (Nanos t = 0; t <= from_seconds(seconds); t += pose_dt) {
    if (t % frame_dt == 0) r.push("image", gray_image(t));
    r.push("pose", pose_at(t, velocity * dfg::to_seconds(t), R));
    r.step();
  }
  return r.outputs<KeyImage>("key_image");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// baseline criterion (eq. 4.1)

TEST(Baseline, SidewaysFlightGivesAKeyImageEveryMinBaseline) {
  // 0.3 m/s to the right, frames every 0.03 m: the first frame beyond 0.2 m is 0.21 m on.
  auto r = NodeRunner::of<KeyImageGate>({{"min_baseline", 0.2}});
  auto keys = fly(r, {0.3, 0, 0}, 3.0);
  ASSERT_EQ(keys.size(), 5u);  // at 0, 0.21, 0.42, 0.63, 0.84 m
  for (std::size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(keys[i]->index, i);
    EXPECT_EQ(keys[i]->stamp, from_seconds(0.7 * static_cast<double>(i)));
    EXPECT_EQ(keys[i]->pose.stamp, keys[i]->stamp);
    EXPECT_NEAR(keys[i]->pose.T.t.x, 0.21 * static_cast<double>(i), 1e-12);
    if (i > 0) {
      const double step = keys[i]->pose.T.t.x - keys[i - 1]->pose.T.t.x;
      EXPECT_GT(step, 0.2);
      EXPECT_LE(step, 0.2 + 0.03 + 1e-12);
    }
  }
  EXPECT_EQ(r.counter("not_key"), 31 - 5);
}

TEST(Baseline, LeftAndUpAndDownTriggerToo) {
  for (const Eigen::Vector3d& v :
       {Eigen::Vector3d(-0.3, 0, 0), Eigen::Vector3d(0, -0.3, 0), Eigen::Vector3d(0, 0.3, 0)}) {
    auto r = NodeRunner::of<KeyImageGate>();
    EXPECT_EQ(fly(r, v, 3.0).size(), 5u) << v.transpose();
  }
}

TEST(Baseline, PureForwardOrBackwardFlightNeverTriggers) {
  for (double v : {1.0, -1.0}) {
    auto r = NodeRunner::of<KeyImageGate>();
    auto keys = fly(r, {0, 0, v}, 3.0);  // 3 m along the optical axis
    ASSERT_EQ(keys.size(), 1u);
    EXPECT_EQ(keys[0]->stamp, 0);
  }
}

TEST(Baseline, TheMotionIsMeasuredInTheKeyImagesCameraFrame) {
  // The camera looks along -x_W (turned 90 degrees left): flying along -x_W is forward (no key
  // image), flying along +z_W is to the camera's right (key images).
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ASSERT_NEAR((R * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(-1, 0, 0)).norm(), 0, 1e-12);
  auto fwd = NodeRunner::of<KeyImageGate>();
  EXPECT_EQ(fly(fwd, {-1.0, 0, 0}, 3.0, R).size(), 1u);
  auto side = NodeRunner::of<KeyImageGate>();
  EXPECT_EQ(fly(side, {0, 0, 0.3}, 3.0, R).size(), 5u);
}

TEST(Baseline, DiagonalMotionCountsOnlyItsSidewaysPart) {
  // 0.3 m/s right and 1 m/s forward: the same key images as pure sideways flight
  auto r = NodeRunner::of<KeyImageGate>();
  auto keys = fly(r, {0.3, 0, 1.0}, 3.0);
  ASSERT_EQ(keys.size(), 5u);
  EXPECT_NEAR(keys[1]->pose.T.t.z, 0.7, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// pairing frames with poses

TEST(Pairing, PoseIsInterpolatedLinearlyAndBySlerp) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const double angle = 0.6;
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d R1 = R0 * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  auto r = NodeRunner::of<KeyImageGate>();
  r.push("pose", pose_at(from_seconds(1.000), {0, 0, 0}, R0));
  r.push("image", gray_image(from_seconds(1.003)));
  r.step();
  EXPECT_TRUE(r.outputs<KeyImage>("key_image").empty());  // held: no pose after it yet
  r.push("pose", pose_at(from_seconds(1.010), {1, 2, -3}, R1));
  r.step();
  auto k = r.last<KeyImage>("key_image");
  ASSERT_TRUE(k);
  EXPECT_EQ(k->stamp, from_seconds(1.003));
  EXPECT_EQ(k->pose.stamp, from_seconds(1.003));
  EXPECT_EQ(k->index, 0u);
  const double u = 0.3;
  EXPECT_LT((t_of(k->pose) - Eigen::Vector3d(u * 1, u * 2, u * -3)).norm(), 1e-12);
  const Eigen::Matrix3d expected = R0 * Eigen::AngleAxisd(u * angle, axis).toRotationMatrix();
  EXPECT_LT((R_of(k->pose) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Pairing, ExactStampNeedsNoLaterPose) {
  auto r = NodeRunner::of<KeyImageGate>();
  r.push("pose", pose_at(100, {0.5, 0, 0}));
  r.push("image", gray_image(100));
  r.step();
  auto k = r.last<KeyImage>("key_image");
  ASSERT_TRUE(k);
  EXPECT_EQ(k->pose.T.t.x, 0.5);
}

TEST(Pairing, FramesBeforeThePosesOrInAGapAreDroppedAndCounted) {
  auto r = NodeRunner::of<KeyImageGate>({{"max_pose_gap_s", 0.1}});
  r.push("image", gray_image(from_seconds(0.5)));  // waits: no pose yet
  r.step();
  r.push("pose", pose_at(from_seconds(1.0), {0, 0, 0}));  // now it is older than every pose
  r.step();
  EXPECT_EQ(r.counter("dropped_no_pose_before"), 1);
  r.push("image", gray_image(from_seconds(1.5)));
  r.push("pose", pose_at(from_seconds(2.0), {1, 0, 0}));  // 1 s between the poses around 1.5
  r.step();
  EXPECT_EQ(r.counter("dropped_pose_gap"), 1);
  EXPECT_TRUE(r.outputs<KeyImage>("key_image").empty());
  r.push("image", gray_image(from_seconds(2.05)));
  r.push("pose", pose_at(from_seconds(2.1), {1, 0, 0}));
  r.step();
  EXPECT_EQ(r.outputs<KeyImage>("key_image").size(), 1u);
}

TEST(Pairing, HeldFramesAreBoundedOldestDroppedFirst) {
  auto r = NodeRunner::of<KeyImageGate>({{"max_held_frames", 2}});
  r.push("pose", pose_at(0, {0, 0, 0}));
  for (int i = 1; i <= 5; ++i) r.push("image", gray_image(from_seconds(0.01 * i)));
  r.step();
  EXPECT_EQ(r.counter("dropped_held_overflow"), 3);
  r.push("pose", pose_at(from_seconds(0.06), {0.5, 0, 0}));
  r.step();
  // frames 4 and 5 remain: 4 is the first key image (x = 1/3 m), 5 only 1/12 m further
  auto keys = r.outputs<KeyImage>("key_image");
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_EQ(keys[0]->stamp, from_seconds(0.04));
  EXPECT_NEAR(keys[0]->pose.T.t.x, 0.5 * 4 / 6, 1e-12);
  EXPECT_EQ(r.counter("not_key"), 1);
  r.stop();
  EXPECT_EQ(r.counter("held_at_stop"), 0);
}

// ---------------------------------------------------------------------------------------------
// undistortion

namespace {
// The radial-tangential model written out (OpenCV's order k1 k2 p1 p2 k3).
Eigen::Vector2d distort_pixel(const CameraModel& c, double u, double v) {
  const double x = (u - c.cx) / c.fx, y = (v - c.cy) / c.fy;
  const double r2 = x * x + y * y;
  const double radial = 1 + c.k1 * r2 + c.k2 * r2 * r2 + c.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y;
  return {c.fx * xd + c.cx, c.fy * yd + c.cy};
}

CameraModel euroc_like_640x360() {
  // EuRoC cam0's lens, scaled to 640x360
  CameraModel c;
  c.width = 640;
  c.height = 360;
  c.fx = 458.654 * 640 / 752;
  c.fy = 457.296 * 640 / 752;
  c.cx = 367.215 * 640 / 752;
  c.cy = 248.375 * 360 / 480;
  c.k1 = -0.28340811;
  c.k2 = 0.07395907;
  c.p1 = 0.00019359;
  c.p2 = 1.76187114e-05;
  return c;
}

// Intensity-weighted centroid of the pixels above `floor` in a window around (u, v).
Eigen::Vector2d centroid(const Image& img, double u, double v, int half, double floor) {
  double s = 0, su = 0, sv = 0;
  for (int y = static_cast<int>(v) - half; y <= static_cast<int>(v) + half; ++y)
    for (int x = static_cast<int>(u) - half; x <= static_cast<int>(u) + half; ++x) {
      if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      const double w = img.data[static_cast<std::size_t>(y * img.step + x)] - floor;
      if (w <= 0) continue;
      s += w;
      su += w * x;
      sv += w * y;
    }
  return s > 0 ? Eigen::Vector2d(su / s, sv / s) : Eigen::Vector2d(-1e9, -1e9);
}
}  // namespace

TEST(Undistortion, KnownPointsLandOnTheirPinholePixelsWithinHalfAPixel) {
  const CameraModel cam = euroc_like_640x360();
  // ideal (undistorted) pixels across the image, corners included
  const std::vector<Eigen::Vector2d> ideal = {{320, 180}, {100, 60}, {540, 60},  {100, 300},
                                              {540, 300}, {40, 180}, {600, 180}, {320, 25}};
  std::vector<Eigen::Vector2d> distorted;
  for (const auto& p : ideal) distorted.push_back(distort_pixel(cam, p.x(), p.y()));
  // the lens moves these points by many pixels: the test can fail
  EXPECT_GT((distorted[1] - ideal[1]).norm(), 10.0);
  // render Gaussian dots (sigma 1.5 px) at the distorted positions
  auto img = std::make_shared<Image>();
  img->width = cam.width;
  img->height = cam.height;
  img->step = cam.width;
  img->data.assign(static_cast<std::size_t>(cam.width * cam.height), 10);
  img->camera = cam;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      double val = 10;
      for (const auto& d : distorted) {
        const double r2 = (x - d.x()) * (x - d.x()) + (y - d.y()) * (y - d.y());
        val += 240 * std::exp(-r2 / (2 * 1.5 * 1.5));
      }
      img->data[static_cast<std::size_t>(y * cam.width + x)] =
          static_cast<std::uint8_t>(std::min(255.0, val));
    }
  auto r = NodeRunner::of<KeyImageGate>();
  img->stamp = 5;
  r.push("pose", pose_at(5, {0, 0, 0}));
  r.push("image", std::shared_ptr<const Image>(img));
  r.step();
  auto k = r.last<KeyImage>("key_image");
  ASSERT_TRUE(k);
  EXPECT_FALSE(k->image.camera.distorted());
  EXPECT_EQ(k->image.camera.fx, cam.fx);
  EXPECT_EQ(k->image.camera.cy, cam.cy);
  EXPECT_EQ(k->image.width, 640);
  EXPECT_EQ(k->image.step, 640);
  EXPECT_EQ(r.counter("undistort_maps_built"), 1);
  double worst = 0, worst_raw = 0;
  for (std::size_t i = 0; i < ideal.size(); ++i) {
    const Eigen::Vector2d c = centroid(k->image, ideal[i].x(), ideal[i].y(), 6, 40);
    EXPECT_LT((c - ideal[i]).norm(), 0.5)
        << "ideal " << ideal[i].transpose() << " found " << c.transpose();
    worst = std::max(worst, (c - ideal[i]).norm());
    worst_raw = std::max(worst_raw, (distorted[i] - ideal[i]).norm());
  }
  std::printf(
      "undistortion: largest error %.3f px (the lens displaces these points by up to %.1f px)\n",
      worst, worst_raw);
  // the maps are reused for the next key image of the same camera
  auto img2 = std::make_shared<Image>(*img);
  img2->stamp = from_seconds(1.0);
  r.push("pose", pose_at(from_seconds(1.0), {1.0, 0, 0}));
  r.push("image", std::shared_ptr<const Image>(img2));
  r.step();
  EXPECT_EQ(r.outputs<KeyImage>("key_image").size(), 2u);
  EXPECT_EQ(r.counter("undistort_maps_built"), 1);
}

TEST(Undistortion, OptimalIntrinsicsAndBgrWithPaddedRows) {
  // A uniform BGR image through the EuRoC lens. 'same' keeps the model; 'optimal' with alpha 0
  // keeps only pixels with a source inside the frame (no black), alpha 1 keeps every source
  // pixel (black corners). Barrel distortion: both zoom out (smaller focal length).
  auto img = std::make_shared<Image>();
  img->stamp = 1;
  img->width = 640;
  img->height = 360;
  img->encoding = Image::Encoding::kBgr8;
  img->step = 640 * 3 + 64;  // padded rows
  img->data.assign(static_cast<std::size_t>(img->step * 360), 77);
  img->camera = euroc_like_640x360();
  auto black_share = [](const Image& k) {
    std::size_t black = 0;
    for (int y = 0; y < k.height; ++y)
      for (int x = 0; x < k.width; ++x)
        black += k.data[static_cast<std::size_t>(y * k.step + 3 * x + 1)] == 0;
    return static_cast<double>(black) / (k.width * k.height);
  };
  std::vector<double> fx, black;
  for (const auto& [mode, alpha] : std::vector<std::pair<std::string, double>>{
           {"same", 0.0}, {"optimal", 0.0}, {"optimal", 1.0}}) {
    auto r = NodeRunner::of<KeyImageGate>({{"output_intrinsics", mode}, {"optimal_alpha", alpha}});
    r.push("pose", pose_at(1, {0, 0, 0}));
    r.push("image", std::shared_ptr<const Image>(img));
    r.step();
    auto k = r.last<KeyImage>("key_image");
    ASSERT_TRUE(k);
    EXPECT_EQ(k->image.encoding, Image::Encoding::kBgr8);
    EXPECT_EQ(k->image.step, 640 * 3);
    EXPECT_TRUE(k->image.consistent());
    EXPECT_FALSE(k->image.camera.distorted());
    EXPECT_EQ(k->image.data[static_cast<std::size_t>(180 * k->image.step + 320 * 3)], 77);
    fx.push_back(k->image.camera.fx);
    black.push_back(black_share(k->image));
  }
  EXPECT_EQ(fx[0], img->camera.fx);
  EXPECT_LT(fx[1], fx[0]);
  EXPECT_LT(fx[2], fx[1]);
  EXPECT_LT(black[1], 0.005);
  EXPECT_GT(black[2], 0.02);
  std::printf("fx same/optimal0/optimal1: %.1f %.1f %.1f; black share %.4f %.4f %.4f\n", fx[0],
              fx[1], fx[2], black[0], black[1], black[2]);
}

// ---------------------------------------------------------------------------------------------
// the static EuRoC excerpt: 95 real frames over 4.7 s, the MAV does not move

namespace {
std::string euroc_dir() {
  std::string d;
  if (const char* e = std::getenv("DFG_DATA"); e && *e)
    d = e;
  else
    d = std::string(DFG_SOURCE_DIR) + "/../shared/data";
  d += "/euroc_v1_01_easy_micro";
  struct stat st {};
  return stat((d + "/mav0/cam0/data.csv").c_str(), &st) == 0 ? d : "";
}

std::vector<std::pair<Nanos, std::vector<double>>> read_rows(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::pair<Nanos, std::vector<double>>> out;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream is(line);
    long long t;
    is >> t;
    std::vector<double> v;
    double x;
    while (is >> x) v.push_back(x);
    out.emplace_back(static_cast<Nanos>(t), v);
  }
  return out;
}
}  // namespace

TEST(EuRoC, StaticExcerptGivesExactlyOneKeyImage) {
  const std::string dir = euroc_dir();
  if (dir.empty()) GTEST_SKIP() << "EuRoC excerpt not found (DFG_DATA or ../shared/data)";
  // cam0 calibration (mav0/cam0/sensor.yaml, as the data README lists it)
  CameraModel cam;
  cam.width = 752;
  cam.height = 480;
  cam.fx = 458.654;
  cam.fy = 457.296;
  cam.cx = 367.215;
  cam.cy = 248.375;
  cam.k1 = -0.28340811;
  cam.k2 = 0.07395907;
  cam.p1 = 0.00019359;
  cam.p2 = 1.76187114e-05;
  Eigen::Matrix4d T_BC;
  T_BC << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008,
      0.0149672133247, 0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797,
      0.999660727178, 0.00981073058949, 0, 0, 0, 1;
  // ground-truth body poses (20 Hz), to camera poses in W = the camera frame at the first row,
  // then interpolated to the IMU stamps (200 Hz) as the pose integrator would deliver them
  auto gt = read_rows(dir + "/groundtruth/V1_01_easy.csv");
  ASSERT_GT(gt.size(), 100u);
  struct P {
    Nanos t;
    Eigen::Quaterniond q;
    Eigen::Vector3d c;
  };
  std::vector<P> cams;
  for (const auto& [t, v] : gt) {
    const Eigen::Matrix3d R_rb =
        Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized().toRotationMatrix();
    const Eigen::Vector3d p_rb(v[0], v[1], v[2]);
    cams.push_back({t, Eigen::Quaterniond(R_rb * T_BC.topLeftCorner<3, 3>()),
                    p_rb + R_rb * T_BC.topRightCorner<3, 1>()});
  }
  const P c0 = cams.front();
  auto imu = read_rows(dir + "/mav0/imu0/data.csv");
  auto frames = read_rows(dir + "/mav0/cam0/data.csv");
  ASSERT_EQ(frames.size(), 95u);
  const Nanos last_frame = frames.back().first;
  auto r = NodeRunner::of<KeyImageGate>();
  std::size_t fi = 0, gi = 0;
  double max_motion = 0;
  for (const auto& row : imu) {
    const Nanos t = row.first;
    if (t > last_frame + from_seconds(0.1)) break;
    while (fi < frames.size() && frames[fi].first <= t) {  // frames that are due come first
      cv::Mat m = cv::imread(dir + "/mav0/cam0/data/" + std::to_string(frames[fi].first) + ".png",
                             cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(m.empty());
      Image img;
      img.stamp = frames[fi].first;
      img.frame_id = "cam0";
      img.width = m.cols;
      img.height = m.rows;
      img.step = static_cast<int>(m.step);
      img.data.assign(m.data, m.data + m.total());
      img.camera = cam;
      r.push("image", std::move(img));
      ++fi;
    }
    while (gi + 1 < cams.size() && cams[gi + 1].t <= t) ++gi;
    const P& a = cams[gi];
    const P& b = cams[gi + 1];
    const double u = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
    const Eigen::Quaterniond q = c0.q.conjugate() * a.q.slerp(u, b.q);
    const Eigen::Vector3d c = c0.q.conjugate() * ((1 - u) * a.c + u * b.c - c0.c);
    max_motion = std::max(max_motion, c.norm());
    r.push("pose", pose_at(t, c, q.toRotationMatrix()));
    r.step();
  }
  r.stop();
  EXPECT_LT(max_motion, 0.01);  // the data README: at most 2 mm
  auto keys = r.outputs<KeyImage>("key_image");
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_EQ(keys[0]->stamp, frames.front().first);
  EXPECT_EQ(keys[0]->image.width, 752);
  EXPECT_EQ(keys[0]->image.frame_id, "cam0");
  EXPECT_FALSE(keys[0]->image.camera.distorted());
  EXPECT_EQ(r.counter("not_key"), 94);
  EXPECT_EQ(r.counter("dropped_no_pose_before") + r.counter("dropped_pose_gap") +
                r.counter("dropped_held_overflow") + r.counter("held_at_stop"),
            0);
}

// ---------------------------------------------------------------------------------------------
// bad input

TEST(BadInput, CorruptImagesAndBadCamerasAreCountedDrops) {
  auto r = NodeRunner::of<KeyImageGate>();
  r.push("pose", pose_at(0, {0, 0, 0}));
  auto empty = std::make_shared<Image>();
  empty->stamp = 1;
  r.push("image", std::shared_ptr<const Image>(empty));
  auto short_data = std::make_shared<Image>(*gray_image(2));
  short_data->data.resize(100);
  r.push("image", std::shared_ptr<const Image>(short_data));
  auto bad_step = std::make_shared<Image>(*gray_image(3));
  bad_step->step = 10;
  r.push("image", std::shared_ptr<const Image>(bad_step));
  auto no_focal = std::make_shared<Image>(*gray_image(4));
  no_focal->camera.fx = 0;
  r.push("image", std::shared_ptr<const Image>(no_focal));
  auto wrong_size = std::make_shared<Image>(*gray_image(5));
  wrong_size->camera.width = 640;
  r.push("image", std::shared_ptr<const Image>(wrong_size));
  auto nan_k = std::make_shared<Image>(*gray_image(6));
  nan_k->camera.k1 = std::numeric_limits<double>::quiet_NaN();
  r.push("image", std::shared_ptr<const Image>(nan_k));
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("dropped_corrupt_image"), 3);
  EXPECT_EQ(r.counter("dropped_bad_camera"), 3);
  EXPECT_TRUE(r.outputs<KeyImage>("key_image").empty());
}

TEST(BadInput, BadPosesAndOutOfOrderStampsAreCountedDrops) {
  auto r = NodeRunner::of<KeyImageGate>();
  Pose nan = pose_at(10, {0, 0, 0});
  nan.T.t.y = std::numeric_limits<double>::quiet_NaN();
  r.push("pose", nan);
  Pose scaled = pose_at(11, {0, 0, 0});
  scaled.T.R[0] = 2.0;
  r.push("pose", scaled);
  r.push("pose", pose_at(20, {0, 0, 0}));
  r.push("pose", pose_at(20, {1, 0, 0}));  // duplicate stamp
  r.push("pose", pose_at(15, {1, 0, 0}));  // older
  r.push("image", gray_image(20));
  r.push("image", gray_image(20));  // duplicate
  r.push("image", gray_image(19));  // older
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("dropped_bad_pose"), 2);
  EXPECT_EQ(r.counter("dropped_pose_out_of_order"), 2);
  EXPECT_EQ(r.counter("dropped_image_out_of_order"), 2);
  auto keys = r.outputs<KeyImage>("key_image");
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_EQ(keys[0]->pose.T.t.x, 0.0);
}

// Found by fuzz/key_image_gate_fuzzer.cpp: width * channels overflowed int in
// Image::consistent(), so a BGR frame 2^31-210 px wide with an 8-byte buffer passed the check
// (undefined behaviour; in practice a wrapped negative row size) and reached the undistorter.
TEST(BadInput, FuzzHugeWidthOverflowingTheRowSizeIsACorruptImage) {
  auto r = NodeRunner::of<KeyImageGate>();
  r.push("pose", pose_at(10, {0, 0, 0}));
  auto wide = std::make_shared<Image>(*gray_image(10));
  wide->encoding = Image::Encoding::kBgr8;
  wide->width = 2147483438;  // * 3 channels > INT_MAX
  wide->height = 1;
  wide->step = 8;
  wide->data.assign(8, 1);
  wide->camera = CameraModel{};
  wide->camera.fx = wide->camera.fy = 100;
  r.push("image", std::shared_ptr<const Image>(wide));
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("dropped_corrupt_image"), 1);
  EXPECT_TRUE(r.outputs<KeyImage>("key_image").empty());
}

// Found by fuzz/key_image_gate_fuzzer.cpp: stamps at the ends of int64 overflowed the pose
// buffer's arithmetic (newest - pose_history_s, and the gap between two poses).
TEST(BadInput, FuzzStampsAtTheEndsOfInt64AreHandled) {
  constexpr Nanos kMin = std::numeric_limits<Nanos>::min(),
                  kMax = std::numeric_limits<Nanos>::max();
  auto r = NodeRunner::of<KeyImageGate>();
  r.push("pose", pose_at(kMin, {0, 0, 0}));  // newest - 5 s would be below INT64_MIN
  r.push("pose", pose_at(kMax, {1, 0, 0}));  // a gap of 2^64 ns
  r.push("image", gray_image(0));            // between the two: in the gap
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("dropped_pose_gap") + r.counter("dropped_no_pose_before"), 1);
  r.push("image", gray_image(kMax));  // exactly on the newest pose
  EXPECT_NO_THROW(r.step());
  ASSERT_EQ(r.outputs<KeyImage>("key_image").size(), 1u);
  EXPECT_EQ(r.outputs<KeyImage>("key_image")[0]->pose.T.t.x, 1.0);
}

// ---------------------------------------------------------------------------------------------
// the plugin (libdfg_key_image_gate.so) as the executor loads it

TEST(Plugin, LoadsThroughTheCatalogAndRuns) {
  const char* dir = std::getenv("DFG_PLUGIN_PATH");
  if (!dir || !*dir) GTEST_SKIP() << "DFG_PLUGIN_PATH not set (ctest sets it)";
  const std::string path = std::string(dir) + "/libdfg_key_image_gate.so";
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) GTEST_SKIP() << path << " not built";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(path))
      << (catalog.failures().empty() ? "" : catalog.failures()[0].reason);
  const dfg::NodeType* t = catalog.find("key_image_gate");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
  auto r = dfg::testing::NodeRunner::create(catalog, "key_image_gate", {{"min_baseline", 0.5}});
  r.push("pose", pose_at(7, {0, 0, 0}));
  r.push("image", gray_image(7));
  r.step();
  ASSERT_EQ(r.outputs<KeyImage>("key_image").size(), 1u);
}
