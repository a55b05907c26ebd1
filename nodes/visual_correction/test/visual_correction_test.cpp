// The node through the harness, on frames rendered by the simulator's ray caster at true poses
// while the IMU pose drifts: the corrected pose follows the truth; a wrong visual measurement is
// gated; bad input is counted and never crashes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include <Eigen/Dense>

#include "dfg/testing.hpp"
#include "dfg_sim/frames.hpp"
#include "dfg_sim/renderer.hpp"
#include "dfg_sim/scene_loader.hpp"
#include "visual_correction.hpp"

using dfg::from_seconds;
using dfg::Nanos;
using dfg::msg::KeyImage;
using dfg::msg::Pose;
using dfg::testing::NodeRunner;
using dfg::visual_correction::CameraPose;
using dfg::visual_correction::to_camera_pose;
using dfg::visual_correction::VisualCorrection;
namespace sim = dfg::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;

dfg::msg::CameraModel camera() {  // the simulated AR.Drone's front camera, undistorted
  dfg::msg::CameraModel c;
  c.width = 640, c.height = 360;
  c.fx = c.fy = 565.0;
  c.cx = 319.5, c.cy = 179.5;
  return c;
}

/// Renders the pylons room (printed walls, two pylons) from true camera poses in S (= W here).
class Camera {
 public:
  Camera()
      : scene_(std::make_shared<sim::Scene>(
            sim::load_scene_text(sim::default_scene_text(), "inline", ""))),
        renderer_(scene_, camera(), sim::RenderSettings{dfg::msg::Image::Encoding::kGray8, 2.0}) {}
  dfg::msg::Image render(const sim::Rigid& T_SC, Nanos stamp, std::uint64_t seed) {
    dfg::msg::Image img;
    renderer_.render(T_SC, 0.0, seed, img, nullptr);
    img.stamp = stamp;
    return img;
  }

 private:
  std::shared_ptr<const sim::Scene> scene_;
  sim::Renderer renderer_;
};

/// Forward at 0.1 m/s, swaying +-0.3 m sideways (4 s) and +-0.1 m up and down (2.5 s), as the
/// evaluation's tracks do; camera along +x of S.
sim::Rigid true_pose(double t) {
  const sim::Vec3 p{0.1 * t, 0.3 * std::sin(2 * kPi * t / 4.0),
                    1.0 + 0.1 * std::sin(2 * kPi * t / 2.5)};
  return sim::Rigid{sim::rot_z(0.0) * sim::R_QC(), p};
}

CameraPose to_pose(const sim::Rigid& T) {
  CameraPose p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.R(r, c) = T.R.m[r * 3 + c];
  p.c = {T.t.x, T.t.y, T.t.z};
  return p;
}

Pose to_msg(const CameraPose& p, Nanos stamp) {
  Pose m;
  m.stamp = stamp;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.T.R.data()) = p.R;
  m.T.t = {p.c.x(), p.c.y(), p.c.z()};
  return m;
}

/// The IMU's pose: the truth with a drift that grows linearly (a velocity bias) and a heading
/// drift about S's z (up).
using Drift = std::function<CameraPose(double t, const CameraPose& truth)>;

CameraPose linear_drift(double t, const CameraPose& truth) {
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(0.002 * t, Eigen::Vector3d::UnitZ()).matrix();
  CameraPose p;
  p.R = Rz * truth.R;
  p.c = Rz * truth.c + Eigen::Vector3d(0.03 * t, -0.02 * t, 0.01 * t);
  return p;
}

struct Flight {
  double imu_error_end = 0, corrected_error_end = 0, corrected_error_max = 0;
  double imu_yaw_error_end = 0, corrected_yaw_error_end = 0;
};

/// Flies `seconds` at `fps` (10 unless told) with IMU poses at about 50 Hz in between;
/// `image_pose` may render a frame from elsewhere than the truth (a wrong measurement).
Flight fly(NodeRunner& r, Camera& cam, double seconds, const Drift& drift,
           const std::function<sim::Rigid(int k, double t)>& image_pose = nullptr,
           double fps = 10.0) {
  Flight f;
  const int frames = static_cast<int>(std::lround(seconds * fps));
  const double period = 1.0 / fps;
  const int poses_per_frame = std::max(1, static_cast<int>(std::lround(period / 0.02)));
  for (int k = 0; k < frames; ++k) {
    const double t = period * k;
    for (int j = 0; j < poses_per_frame; ++j) {  // IMU poses before the frame
      const double ti = t - period + period * (j + 1) / poses_per_frame;
      if (ti < 0) continue;
      r.push("imu_pose", to_msg(drift(ti, to_pose(true_pose(ti))), from_seconds(ti) + 1));
    }
    const Nanos stamp = from_seconds(t) + 1;
    KeyImage frame;
    frame.stamp = stamp;
    frame.index = static_cast<std::uint64_t>(k);
    const sim::Rigid shown = image_pose ? image_pose(k, t) : true_pose(t);
    frame.image = cam.render(shown, stamp, static_cast<std::uint64_t>(k + 1));
    frame.image.camera = camera();
    const CameraPose truth = to_pose(true_pose(t));
    const CameraPose imu = drift(t, truth);
    frame.pose = to_msg(imu, stamp);
    r.push("imu_frame", frame);
    r.step();
    auto out = r.last<KeyImage>("frame");
    if (!out || out->stamp != stamp) continue;
    CameraPose corrected;
    EXPECT_TRUE(to_camera_pose(out->pose, corrected));
    EXPECT_TRUE(out->pose.has_covariance);
    const double err = (corrected.c - truth.c).norm();
    f.corrected_error_max = std::max(f.corrected_error_max, err);
    f.corrected_error_end = err;
    f.imu_error_end = (imu.c - truth.c).norm();
    f.imu_yaw_error_end = Eigen::AngleAxisd(imu.R * truth.R.transpose()).angle() * 180 / kPi;
    f.corrected_yaw_error_end =
        Eigen::AngleAxisd(corrected.R * truth.R.transpose()).angle() * 180 / kPi;
  }
  return f;
}

void report(const char* what, const Flight& f, const NodeRunner& r) {
  std::printf(
      "[%s] IMU %.3f m %.3f deg, corrected %.3f m (max %.3f) %.3f deg; frames %lld, fused %lld, "
      "rejected %lld, no measurement %lld, landmarks %lld, outliers %lld, resets %lld\n",
      what, f.imu_error_end, f.imu_yaw_error_end, f.corrected_error_end, f.corrected_error_max,
      f.corrected_yaw_error_end, static_cast<long long>(r.counter("frames")),
      static_cast<long long>(r.counter("fused")), static_cast<long long>(r.counter("rejected")),
      static_cast<long long>(r.counter("no_measurement")),
      static_cast<long long>(r.counter("landmarks_created")),
      static_cast<long long>(r.counter("landmark_outliers")),
      static_cast<long long>(r.counter("tracker_resets")));
}

// The drift rates of the test, known to the filter (the defaults are the simulator's navdata).
// W is S here: z up.
dfg::Value::Map test_params() {
  return {{"initial_velocity", 0.04},
          {"velocity_walk", 0.005},
          {"up", dfg::Value::List{dfg::Value(0.0), dfg::Value(0.0), dfg::Value(1.0)}}};
}

}  // namespace

TEST(VisualCorrection, HoldsADriftingImuPoseToTheLandmarks) {
  Camera cam;
  auto r = NodeRunner::of<VisualCorrection>(test_params());
  const Flight f = fly(r, cam, 12.0, linear_drift);
  report("drift", f, r);
  ASSERT_GT(r.counter("fused"), 60);
  EXPECT_GT(f.imu_error_end, 0.4);
  EXPECT_LT(f.corrected_error_end, 0.25 * f.imu_error_end);
  EXPECT_LT(f.corrected_error_end, 0.08);
  // The heading is corrected far less: landmarks made while it drifts carry its error, and
  // only those made before hold it (1.23 against 1.36 deg when written). Less, never more.
  EXPECT_LT(f.corrected_yaw_error_end, f.imu_yaw_error_end);
  // The IMU poses come out corrected as well, one per input, with a covariance.
  const auto poses = r.outputs<Pose>("pose");
  ASSERT_GT(poses.size(), 500u);
  EXPECT_TRUE(poses.back()->has_covariance);
  EXPECT_GT(poses.back()->covariance[0], 0.0);
}

TEST(VisualCorrection, SmoothingSpreadsEachCorrectionOverTime) {
  // The same drifting flight with the published correction at once and following the filter
  // with a 2 s time constant: the largest change of the correction between two consecutive
  // IMU poses shrinks, and the drift is still taken out (more slowly).
  double largest_step[2] = {0, 0}, end_error[2] = {0, 0};
  for (int smoothed = 0; smoothed < 2; ++smoothed) {
    Camera cam;
    auto params = test_params();
    params["smoothing_s"] = smoothed ? 2.0 : 0.0;
    auto r = NodeRunner::of<VisualCorrection>(params);
    const Flight f = fly(r, cam, 12.0, linear_drift);
    end_error[smoothed] = f.corrected_error_end;
    Eigen::Vector3d last_offset = Eigen::Vector3d::Zero();
    bool first = true;
    for (const auto& p : r.outputs<Pose>("pose")) {
      CameraPose out;
      ASSERT_TRUE(to_camera_pose(*p, out));
      const double t = dfg::to_seconds(p->stamp);
      const Eigen::Vector3d offset = out.c - linear_drift(t, to_pose(true_pose(t))).c;
      if (!first)
        largest_step[smoothed] = std::max(largest_step[smoothed], (offset - last_offset).norm());
      last_offset = offset;
      first = false;
    }
  }
  std::printf(
      "[smoothing] largest step of the correction %.4f m at once, %.4f m smoothed; end "
      "error %.3f / %.3f m\n",
      largest_step[0], largest_step[1], end_error[0], end_error[1]);
  EXPECT_LT(largest_step[1], 0.5 * largest_step[0]);
  EXPECT_LT(end_error[1], 0.1);
}

TEST(VisualCorrection, WithoutDriftTheCorrectionStaysSmall) {
  Camera cam;
  auto r = NodeRunner::of<VisualCorrection>(test_params());
  const Flight f = fly(r, cam, 6.0, [](double, const CameraPose& p) { return p; });
  report("no drift", f, r);
  ASSERT_GT(r.counter("fused"), 20);
  EXPECT_LT(f.corrected_error_max, 0.03);
}

TEST(VisualCorrection, AFasterCameraIsTrackedAtTheFramePeriod) {
  // A 20 fps camera with frame_period_s 0.07: every frame comes out again, corrected, but only
  // every other one is tracked and measured (the correction's own rate, as at 10 fps), and the
  // drift is held as well as at 10 fps.
  Camera cam;
  auto params = test_params();
  params["frame_period_s"] = 0.07;
  auto r = NodeRunner::of<VisualCorrection>(params);
  const Flight f = fly(r, cam, 12.0, linear_drift, nullptr, 20.0);
  report("20 fps, tracked at 10", f, r);
  EXPECT_EQ(r.counter("frames"), 240);
  EXPECT_EQ(r.counter("not_tracked"), 120);
  EXPECT_EQ(r.outputs<KeyImage>("frame").size(), 240u);
  ASSERT_GT(r.counter("fused"), 60);
  EXPECT_LE(r.counter("measurements"), 120);
  EXPECT_GT(f.imu_error_end, 0.4);
  EXPECT_LT(f.corrected_error_end, 0.08);
  // A frame in between carries the filter's correction of its own time: no measurement was
  // fused since the tracked frame before it, so its correction (corrected centre minus IMU
  // centre) is that frame's but for the drift's rate over 50 ms (0.037 m/s here: 1.9 mm),
  // where a frame that kept the last tracked frame's pose would be off by the drone's motion
  // in between (6-27 mm on this path).
  const auto frames = r.outputs<KeyImage>("frame");
  const auto offset = [&](std::size_t i) {
    CameraPose out;
    EXPECT_TRUE(to_camera_pose(frames[i]->pose, out));
    const double t = dfg::to_seconds(frames[i]->stamp);
    return Eigen::Vector3d(out.c - linear_drift(t, to_pose(true_pose(t))).c);
  };
  double largest = 0;
  for (std::size_t i = 1; i < frames.size(); i += 2)
    largest = std::max(largest, (offset(i) - offset(i - 1)).norm());
  std::printf("[20 fps] largest change of the correction into a frame in between: %.5f m\n",
              largest);
  EXPECT_LT(largest, 0.004);
}

TEST(VisualCorrection, AWrongVisualMeasurementIsGated) {
  // At one frame the camera shows a view 0.25 m to the side of where the drone is (as a PnP on
  // tracks that slid would say): the filter, sure of its pose to a few centimetres, rejects it.
  Camera cam;
  auto r = NodeRunner::of<VisualCorrection>(test_params());
  constexpr int kWrong = 50;
  const Flight f = fly(
      r, cam, 7.0, [](double, const CameraPose& p) { return p; },
      [](int k, double t) {
        sim::Rigid T = true_pose(t);
        if (k == kWrong) T.t.y += 0.25;
        return T;
      });
  report("wrong frame", f, r);
  EXPECT_GE(r.counter("rejected"), 1);
  EXPECT_LT(f.corrected_error_max, 0.05) << "the wrong measurement was fused";
}

TEST(VisualCorrection, FindsKeptLandmarksAgainAfterEveryTrackWasLost) {
  // Two black frames cut every track, then the drone hovers: no new landmark can be
  // triangulated (no parallax). The landmarks are kept with their descriptors, and the next
  // search finds them where the filter's pose puts them, so measurements resume; without the
  // kept landmarks (map_size 0) none comes back and nothing is measured.
  for (const int map_size : {1500, 0}) {
    Camera cam;
    auto params = test_params();
    params["map_size"] = map_size;
    auto r = NodeRunner::of<VisualCorrection>(params);
    std::int64_t fused_before = 0;
    for (int k = 0; k < 60; ++k) {
      const Nanos stamp = from_seconds(0.1 * k) + 1;
      const sim::Rigid T = true_pose(0.1 * std::min(k, 41));  // hovering from frame 41 on
      r.push("imu_pose", to_msg(to_pose(T), stamp));
      KeyImage frame;
      frame.stamp = stamp;
      frame.image = cam.render(T, stamp, static_cast<std::uint64_t>(k + 1));
      frame.image.camera = camera();
      if (k == 40 || k == 41) std::fill(frame.image.data.begin(), frame.image.data.end(), 0);
      frame.pose = to_msg(to_pose(T), stamp);
      r.push("imu_frame", frame);
      r.step();
      if (k == 41) fused_before = r.counter("fused");
    }
    const std::int64_t fused_after = r.counter("fused") - fused_before;
    std::printf("[map_size %d] refound %lld, fused in the 18 frames after the cut %lld\n", map_size,
                static_cast<long long>(r.counter("landmarks_refound")),
                static_cast<long long>(fused_after));
    if (map_size > 0) {
      // 21 found again, 6 frames fused when written: a search every 5 frames, and a PnP needs
      // 12 landmarks, which the second search completes.
      EXPECT_GT(r.counter("landmarks_refound"), 12);
      EXPECT_GE(fused_after, 4);
    } else {
      EXPECT_EQ(r.counter("landmarks_refound"), 0);
      EXPECT_EQ(fused_after, 0);
    }
  }
}

TEST(VisualCorrection, BadInputIsCountedNeverFused) {
  Camera cam;
  auto r = NodeRunner::of<VisualCorrection>();
  const CameraPose truth = to_pose(true_pose(0));
  KeyImage good;
  good.stamp = from_seconds(0.1);
  good.image = cam.render(true_pose(0), good.stamp, 1);
  good.image.camera = camera();
  good.pose = to_msg(truth, good.stamp);
  r.push("imu_frame", good);
  r.step();
  EXPECT_EQ(r.outputs<KeyImage>("frame").size(), 1u);

  KeyImage corrupt = good;  // a buffer shorter than its size says
  corrupt.stamp = from_seconds(0.2);
  corrupt.image.data.resize(100);
  r.push("imu_frame", corrupt);
  r.step();               // one at a time: the port's queue holds 4
  KeyImage depth = good;  // a depth image
  depth.stamp = from_seconds(0.3);
  depth.image.encoding = dfg::msg::Image::Encoding::kDepth32F;
  r.push("imu_frame", depth);
  r.step();
  KeyImage distorted = good;  // not undistorted
  distorted.stamp = from_seconds(0.4);
  distorted.image.camera.k1 = -0.3;
  r.push("imu_frame", distorted);
  r.step();
  KeyImage wrong_size = good;  // a camera model for another image size
  wrong_size.stamp = from_seconds(0.45);
  wrong_size.image.camera.width = 320;
  r.push("imu_frame", wrong_size);
  r.step();
  KeyImage nan_pose = good;
  nan_pose.stamp = from_seconds(0.5);
  nan_pose.pose.T.t.x = NAN;
  r.push("imu_frame", nan_pose);
  r.step();
  KeyImage not_rotation = good;
  not_rotation.stamp = from_seconds(0.6);
  not_rotation.pose.T.R[0] = 2.0;
  r.push("imu_frame", not_rotation);
  r.step();
  KeyImage old = good;  // not newer than the first
  r.push("imu_frame", old);
  r.step();
  r.step();
  EXPECT_EQ(r.counter("dropped_bad_image"), 4);
  EXPECT_EQ(r.counter("dropped_bad_pose"), 2);
  EXPECT_EQ(r.counter("dropped_out_of_order"), 1);
  EXPECT_EQ(r.outputs<KeyImage>("frame").size(), 1u);

  // A blank frame and a pose jump: published (the pose is the filter's), no measurement.
  KeyImage blank = good;
  blank.stamp = from_seconds(0.7);
  std::fill(blank.image.data.begin(), blank.image.data.end(), 0);
  r.push("imu_frame", blank);
  r.step();
  KeyImage jump = good;
  jump.stamp = from_seconds(0.8);
  jump.pose.T.t.x += 3.0;
  r.push("imu_frame", jump);
  r.step();
  r.step();
  EXPECT_EQ(r.counter("pose_jumps"), 1);
  EXPECT_EQ(r.counter("fused"), 0);

  // Poses: NaN and out of order dropped, counted; the others come out.
  r.push("imu_pose", to_msg(truth, from_seconds(1.0)));
  Pose bad = to_msg(truth, from_seconds(1.1));
  bad.T.R[4] = NAN;
  r.push("imu_pose", bad);
  r.push("imu_pose", to_msg(truth, from_seconds(0.9)));
  r.push("imu_pose", to_msg(truth, from_seconds(1.2)));
  r.step();
  EXPECT_EQ(r.counter("dropped_bad_pose"), 3);
  EXPECT_EQ(r.counter("dropped_pose_out_of_order"), 1);
  EXPECT_EQ(r.outputs<Pose>("pose").size(), 2u);
}

TEST(VisualCorrection, RejectsInconsistentParameters) {
  EXPECT_THROW(NodeRunner::of<VisualCorrection>({{"min_range", 5.0}, {"max_range", 1.0}}),
               dfg::ValueError);
  EXPECT_THROW(NodeRunner::of<VisualCorrection>({{"min_tracks", 300}, {"max_tracks", 100}}),
               dfg::ValueError);
}
