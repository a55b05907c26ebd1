// The five_point node on exact synthetic geometry, on the EuRoC stereo pair (the calibrated
// extrinsic is the truth) and on the lcd_frames pairs (the motion-capture ground truth is the
// truth), always from a deliberately wrong prior; and on bad input.
#include <gtest/gtest.h>

#include <array>

#include <cstdlib>

#include <Eigen/Geometry>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "camera_geometry.hpp"
#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "euroc.hpp"
#include "five_point.hpp"

using dfg::five_point::FivePoint;
using dfg::five_point::RigidPose;
using dfg::msg::Features;
using dfg::msg::KeyImage;
using dfg::msg::Matches;
using dfg::msg::RelativePose;
using dfg::testing::NodeRunner;

namespace {

constexpr double kDeg = M_PI / 180.0;

RigidPose rigid(const cv::Matx44d& T) {
  RigidPose p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = T(r, c);
    p.t(r) = T(r, 3);
  }
  return p;
}

/// A wrong prior for camera 2: its orientation turned by rot_deg, its centre moved around
/// camera 1 by dir_deg (the baseline length is kept: it is what the node takes from the prior).
RigidPose perturbed(const RigidPose& p1, const RigidPose& p2, double rot_deg, double dir_deg) {
  RigidPose q;
  q.R = Eigen::AngleAxisd(rot_deg * kDeg, Eigen::Vector3d(0.3, 0.9, 0.3).normalized())
            .toRotationMatrix() *
        p2.R;
  const Eigen::Vector3d b = p2.t - p1.t;
  const Eigen::Vector3d axis = b.cross(Eigen::Vector3d(0.2, 1, 0.1)).normalized();
  q.t = p1.t + Eigen::AngleAxisd(dir_deg * kDeg, axis) * b;
  return q;
}

struct Errors {
  double rot_deg, dir_deg;
};
/// Rotation and translation-direction error of camera 2 (camera 1 is exact in every test).
Errors errors(const RigidPose& p1, const RigidPose& truth, const RigidPose& est) {
  const double rot = dfg::five_point::rotation_angle(truth.R.transpose() * est.R) / kDeg;
  const Eigen::Vector3d a = (truth.t - p1.t).normalized(), b = (est.t - p1.t).normalized();
  return {rot, std::acos(std::clamp(a.dot(b), -1.0, 1.0)) / kDeg};
}

dfg::msg::Pose pose_msg(const RigidPose& p, dfg::Nanos stamp) {
  dfg::msg::Pose m;
  m.stamp = stamp;
  dfg::five_point::to_msg(p, m);
  return m;
}

std::shared_ptr<KeyImage> bare_key_image(const RigidPose& pose, dfg::Nanos stamp) {
  auto k = std::make_shared<KeyImage>();
  k->stamp = stamp;
  k->image.width = k->image.camera.width = 752;
  k->image.height = k->image.camera.height = 480;
  k->image.camera.fx = 458.654;
  k->image.camera.fy = 457.296;
  k->image.camera.cx = 367.215;
  k->image.camera.cy = 248.375;
  k->pose = pose_msg(pose, stamp);
  return k;
}

/// Synthetic scene: n points 2..10 m in front of camera 1, seen by both cameras (exact
/// projections + gaussian noise), then a fraction replaced by random outlier pairs.
struct Synthetic {
  RigidPose p1, p2;
  std::shared_ptr<const Matches> matches;
  std::vector<bool> inlier;
};
Synthetic synthetic(int n, double outliers, double noise_px, const RigidPose& prior2,
                    unsigned seed = 7, double z_min = 2, double z_max = 10,
                    bool fill_view = false) {
  Synthetic s;
  s.p1.R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  s.p1.t = {1.0, -2.0, 0.5};
  const Eigen::Matrix3d Rrel =
      Eigen::AngleAxisd(8 * kDeg, Eigen::Vector3d(0.1, 1, 0.2).normalized()).toRotationMatrix();
  s.p2.R = s.p1.R * Rrel;                                     // camera 2 -> world
  s.p2.t = s.p1.t + s.p1.R * Eigen::Vector3d(0.4, 0.1, 0.1);  // mostly sideways
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-0.6, 0.6), uy(-0.4, 0.4), uz(z_min, z_max),
      upx(0, 752), upy(0, 480);
  std::normal_distribution<double> noise(0, noise_px);
  auto k1 = bare_key_image(s.p1, 100),
       k2 = bare_key_image(prior2.R.allFinite() ? prior2 : s.p2, 200);
  if (!prior2.R.allFinite() || !prior2.t.allFinite()) k2->pose = pose_msg(prior2, 200);
  auto f1 = std::make_shared<Features>(), f2 = std::make_shared<Features>();
  f1->stamp = 100;
  f2->stamp = 200;
  f1->key_image = k1;
  f2->key_image = k2;
  auto m = std::make_shared<Matches>();
  m->stamp = 200;
  const auto& c = k1->image.camera;
  while (static_cast<int>(f1->keypoints.size()) < n) {
    const double z = uz(rng), spread = fill_view ? z : 10.0;  // fill_view: x, y grow with depth
    const Eigen::Vector3d Xc1(ux(rng) * spread, uy(rng) * spread, z);
    const Eigen::Vector3d Xw = s.p1.R * Xc1 + s.p1.t;
    const Eigen::Vector3d Xc2 = s.p2.R.transpose() * (Xw - s.p2.t);
    if (Xc2.z() < 0.5) continue;
    const double u1 = c.fx * Xc1.x() / Xc1.z() + c.cx, v1 = c.fy * Xc1.y() / Xc1.z() + c.cy;
    const double u2 = c.fx * Xc2.x() / Xc2.z() + c.cx, v2 = c.fy * Xc2.y() / Xc2.z() + c.cy;
    if (u1 < 0 || u1 >= 752 || v1 < 0 || v1 >= 480 || u2 < 0 || u2 >= 752 || v2 < 0 || v2 >= 480)
      continue;
    const bool out = static_cast<double>(f1->keypoints.size()) < outliers * n;
    const int i = static_cast<int>(f1->keypoints.size());
    if (out) {
      f1->keypoints.push_back({static_cast<float>(upx(rng)), static_cast<float>(upy(rng))});
      f2->keypoints.push_back({static_cast<float>(upx(rng)), static_cast<float>(upy(rng))});
    } else {
      f1->keypoints.push_back(
          {static_cast<float>(u1 + noise(rng)), static_cast<float>(v1 + noise(rng))});
      f2->keypoints.push_back(
          {static_cast<float>(u2 + noise(rng)), static_cast<float>(v2 + noise(rng))});
    }
    m->matches.push_back({i, i, 0});
    s.inlier.push_back(!out);
  }
  m->first = f1;
  m->second = f2;
  s.matches = m;
  return s;
}

/// The inlier mask against the truth: true inliers kept, outliers kept, true inliers, marked.
std::array<int, 4> mask_counts(const std::vector<bool>& truth,
                               const std::vector<std::uint8_t>& mask) {
  std::array<int, 4> c{};
  for (std::size_t k = 0; k < truth.size(); ++k) {
    c[0] += truth[k] && mask[k];
    c[1] += !truth[k] && mask[k];
    c[2] += truth[k];
    c[3] += mask[k] != 0;
  }
  return c;
}

std::shared_ptr<const RelativePose> run(NodeRunner& r, std::shared_ptr<const Matches> m) {
  r.clear_outputs();
  r.push("matches", std::move(m));
  r.step();
  return r.last<RelativePose>("relative_pose");
}

/// A real pair: undistorted images, their true poses, SIFT + ratio/back-matching done here once.
struct RealPair {
  std::string name;
  RigidPose p1, p2;  // truth
  euroc::Camera c1, c2;
  std::shared_ptr<const Features> f1, f2;  // their key images carry no pose yet
  std::vector<dfg::msg::Match> matches;
};

void describe(RealPair& p, const cv::Mat& img1, const cv::Mat& img2, int n_features = 1000) {
  p.f1 = std::make_shared<Features>(
      euroc::features(euroc::key_image(img1, p.c1, cv::Matx44d::eye(), 1000, 0), n_features));
  p.f2 = std::make_shared<Features>(
      euroc::features(euroc::key_image(img2, p.c2, cv::Matx44d::eye(), 2000, 1), n_features));
  p.matches = euroc::match(*p.f1, *p.f2);
}

/// The pair's matches with camera 1 at its true pose and camera 2 at `prior2`.
std::shared_ptr<const Matches> real_matches(const RealPair& p, const RigidPose& prior2) {
  auto with_pose = [](const std::shared_ptr<const Features>& f, const RigidPose& pose) {
    auto k = std::make_shared<KeyImage>(*f->key_image);
    k->pose = pose_msg(pose, k->stamp);
    auto g = std::make_shared<Features>(*f);
    g->key_image = k;
    return g;
  };
  auto m = std::make_shared<Matches>();
  m->stamp = 2000;
  m->first = with_pose(p.f1, p.p1);
  m->second = with_pose(p.f2, prior2);
  m->matches = p.matches;
  return m;
}

std::vector<RealPair> stereo_pairs() {
  std::vector<RealPair> out;
  const auto c0 = euroc::load_camera(0), c1 = euroc::load_camera(1);
  // W = a world frame in which cam0 sits somewhere, turned: the node must compose properly
  RigidPose w0;
  w0.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  w0.t = {2, -1, 0.5};
  const RigidPose rel = rigid(euroc::T_c0_c1(c0, c1));
  for (const char* stamp : {"1403715273262142976", "1403715274262142976", "1403715275262142976",
                            "1403715276262142976", "1403715277262142976"}) {
    RealPair p;
    p.name = std::string("stereo ") + stamp;
    p.c1 = c0;
    p.c2 = c1;
    p.p1 = w0;
    p.p2.R = w0.R * rel.R;
    p.p2.t = w0.t + w0.R * rel.t;
    describe(p, euroc::undistort(cv::imread(euroc::cam_image(0, stamp), cv::IMREAD_GRAYSCALE), c0),
             euroc::undistort(cv::imread(euroc::cam_image(1, stamp), cv::IMREAD_GRAYSCALE), c1));
    out.push_back(p);
  }
  return out;
}

std::vector<RealPair> lcd_pairs() {
  // frames.csv: pair A = img_1 (t 1403715288312142976) -> img_0 (1403715386762142976),
  //             pair B = img_3 (1403715400262142976) -> img_2 (1403715400762142976)
  const auto c0 = euroc::load_camera(0);
  std::vector<RealPair> out;
  const std::vector<std::tuple<const char*, int, std::int64_t, int, std::int64_t>> pairs{
      {"lcd A", 1, 1403715288312142976, 0, 1403715386762142976},
      {"lcd B", 3, 1403715400262142976, 2, 1403715400762142976}};
  for (const auto& [name, i1, t1, i2, t2] : pairs) {
    RealPair p;
    p.name = name;
    p.c1 = p.c2 = c0;
    p.p1 = rigid(euroc::ground_truth(t1) * c0.T_BS);  // world_T_cam0 = world_T_body * body_T_cam0
    p.p2 = rigid(euroc::ground_truth(t2) * c0.T_BS);
    auto img = [&](int i) {
      return euroc::undistort(
          cv::imread(euroc::root() + "/lcd_frames/left_img_" + std::to_string(i) + ".png",
                     cv::IMREAD_GRAYSCALE),
          c0);
    };
    describe(p, img(i1), img(i2));
    out.push_back(p);
  }
  return out;
}

struct Outcome {
  bool refined = false;
  Errors prior{}, est{};
  int inliers = 0;
  std::size_t matches = 0;
};

Outcome evaluate(const RealPair& p, const char* method, double rot_deg, double dir_deg) {
  const RigidPose prior = perturbed(p.p1, p.p2, rot_deg, dir_deg);
  auto r = NodeRunner::of<FivePoint>({{"method", method}});
  auto m = real_matches(p, prior);
  auto out = run(r, m);
  Outcome o;
  if (!out) return o;
  o.refined = out->refined;
  o.prior = errors(p.p1, p.p2, prior);
  o.est = errors(p.p1, p.p2, dfg::five_point::from_msg(out->second));
  o.inliers = out->inliers;
  o.matches = m->matches.size();
  EXPECT_NEAR((dfg::five_point::from_msg(out->second).t - p.p1.t).norm(), (prior.t - p.p1.t).norm(),
              1e-9)
      << "the baseline length comes from the prior";
  return o;
}

}  // namespace

TEST(FivePoint, ExactSyntheticGeometryIsRecoveredFromAWrongPrior) {
  for (const char* method :
       {"ransac", "lmeds", "usac_default", "usac_fast", "usac_accurate", "usac_magsac"}) {
    SCOPED_TRACE(method);
    Synthetic s0 = synthetic(300, 0.2, 0.0, RigidPose{});
    const RigidPose prior = perturbed(s0.p1, s0.p2, 5, 20);
    Synthetic s = synthetic(300, 0.2, 0.0, prior);
    auto r = NodeRunner::of<FivePoint>({{"method", method}});
    auto out = run(r, s.matches);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->refined);
    EXPECT_EQ(r.counter("refined"), 1);
    EXPECT_EQ(out->stamp, 200);
    EXPECT_EQ(out->second.stamp, 200);
    EXPECT_EQ(out->matches.get(), s.matches.get());
    EXPECT_EQ(out->first.T, s.matches->first->key_image->pose.T);
    EXPECT_EQ(out->second_prior.T, s.matches->second->key_image->pose.T);
    const Errors e = errors(s.p1, s.p2, dfg::five_point::from_msg(out->second));
    EXPECT_LT(e.rot_deg, 0.01);
    EXPECT_LT(e.dir_deg, 0.05);
    EXPECT_NEAR((dfg::five_point::from_msg(out->second).t - s.p1.t).norm(),
                (prior.t - s.p1.t).norm(), 1e-12);
    const auto [true_kept, false_kept, n_true, marked] = mask_counts(s.inlier, out->inlier_mask);
    EXPECT_EQ(marked, out->inliers);
    EXPECT_GE(true_kept, 0.95 * n_true);
    EXPECT_LE(false_kept, 2);
  }
}

TEST(FivePoint, NoisySyntheticGeometryPerMethod) {
  // 500 correspondences, 0.5 px noise, 20% outliers (docs/platform.md's reference setting) and 50%,
  // 5 scenes each, with and without the Levenberg-Marquardt step. Bounds (refined): the largest
  // error measured over all methods (README) with a margin.
  const char* methods[] = {"ransac",    "lmeds",         "usac_default",
                           "usac_fast", "usac_accurate", "usac_magsac"};
  for (double outliers : {0.2, 0.5}) {
    for (const char* method : methods) {
      if (outliers > 0.45 && std::string(method) == "lmeds") continue;  // breaks down at 50%
      double median_dir[2] = {0, 0};
      for (int iterations : {0, 10}) {
        std::vector<double> rot, dir;
        for (unsigned seed = 1; seed <= 5; ++seed) {
          Synthetic s0 = synthetic(500, outliers, 0.5, RigidPose{}, seed);
          Synthetic s = synthetic(500, outliers, 0.5, perturbed(s0.p1, s0.p2, 5, 20), seed);
          auto r =
              NodeRunner::of<FivePoint>({{"method", method}, {"refine_iterations", iterations}});
          auto out = run(r, s.matches);
          ASSERT_TRUE(out && out->refined) << method;
          const Errors e = errors(s.p1, s.p2, dfg::five_point::from_msg(out->second));
          rot.push_back(e.rot_deg);
          dir.push_back(e.dir_deg);
        }
        std::sort(rot.begin(), rot.end());
        std::sort(dir.begin(), dir.end());
        median_dir[iterations > 0] = dir[2];
        std::printf(
            "%-14s %2.0f%% outliers, LM %2d: rotation error median %.3f max %.3f deg, direction "
            "median "
            "%.3f max %.3f deg\n",
            method, 100 * outliers, iterations, rot[2], rot[4], dir[2], dir[4]);
        if (iterations >
            0) {  // measured: 20%: <= 0.092 / 1.21 deg; 50%: <= 0.253 / 3.72 deg (ransac)
          EXPECT_LT(rot[4], outliers < 0.3 ? 0.2 : 0.4) << method;
          EXPECT_LT(dir[4], outliers < 0.3 ? 2.0 : 5.0) << method;
        }
      }
      EXPECT_LT(median_dir[1], median_dir[0] + 0.05)
          << method << ": the refinement must not make it worse";
    }
  }
}

TEST(FivePoint, EurocStereoPairGivesTheCalibratedExtrinsic) {
  if (!euroc::available()) GTEST_SKIP() << "EuRoC data not found under " << euroc::root();
  const auto pairs = stereo_pairs();
  for (const char* method :
       {"ransac", "lmeds", "usac_default", "usac_fast", "usac_accurate", "usac_magsac"}) {
    for (const auto& p : pairs) {
      const Outcome o = evaluate(p, method, 5, 40);
      std::printf(
          "%-14s %s: %zu matches, %d inliers, rotation error %.2f deg (prior %.1f), direction %.2f "
          "deg (prior %.1f)\n",
          method, p.name.c_str(), o.matches, o.inliers, o.est.rot_deg, o.prior.rot_deg,
          o.est.dir_deg, o.prior.dir_deg);
      EXPECT_TRUE(o.refined) << method << " " << p.name;
      // measured over 5 frames x 5 methods: rotation <= 0.23 deg, direction <= 6.0 deg (the
      // 0.11 m baseline fixes the direction weakly); the prior was 5 and 40 deg off
      EXPECT_LT(o.est.rot_deg, 0.5) << method << " " << p.name;
      EXPECT_LT(o.est.dir_deg, 9.0) << method << " " << p.name;
    }
  }
}

TEST(FivePoint, EurocLcdPairsGiveTheGroundTruthMotion) {
  if (!euroc::available()) GTEST_SKIP() << "EuRoC data not found under " << euroc::root();
  const auto pairs = lcd_pairs();
  // the ground truth itself, as the data README describes it
  EXPECT_NEAR((pairs[0].p2.t - pairs[0].p1.t).norm(), 0.43, 0.01);
  EXPECT_NEAR(dfg::five_point::rotation_angle(pairs[0].p1.R.transpose() * pairs[0].p2.R) / kDeg,
              37.5, 0.5);
  EXPECT_NEAR((pairs[1].p2.t - pairs[1].p1.t).norm(), 0.32, 0.01);
  EXPECT_NEAR(dfg::five_point::rotation_angle(pairs[1].p1.R.transpose() * pairs[1].p2.R) / kDeg,
              15.6, 0.5);
  for (const char* method :
       {"ransac", "lmeds", "usac_default", "usac_fast", "usac_accurate", "usac_magsac"}) {
    for (const auto& p : pairs) {
      const Outcome o = evaluate(p, method, 5, 30);
      std::printf(
          "%-14s %s: %zu matches, %d inliers, rotation error %.2f deg (prior %.1f), direction %.2f "
          "deg (prior %.1f)\n",
          method, p.name.c_str(), o.matches, o.inliers, o.est.rot_deg, o.prior.rot_deg,
          o.est.dir_deg, o.prior.dir_deg);
      EXPECT_TRUE(o.refined) << method << " " << p.name;
      // measured over 2 pairs x 5 methods: rotation <= 2.36 deg, direction <= 8.4 deg; the prior
      // was 5 and 30 deg off
      EXPECT_LT(o.est.rot_deg, 3.0) << method << " " << p.name;
      EXPECT_LT(o.est.dir_deg, 11.0) << method << " " << p.name;
    }
  }
}

TEST(FivePoint, UnrefinedPassesThePriorWithTheMatchesThatFitIt) {
  // min_inliers above the match count: the prior (here the truth) goes on unrefined, and its
  // inlier mask marks the matches consistent with the prior's epipolar geometry
  Synthetic s0 = synthetic(200, 0.25, 0.0, RigidPose{});
  Synthetic s = synthetic(200, 0.25, 0.0, s0.p2);
  auto r = NodeRunner::of<FivePoint>({{"min_inliers", 500}});
  auto out = run(r, s.matches);
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->refined);
  EXPECT_EQ(r.counter("unrefined_too_few_matches"), 1);
  EXPECT_EQ(out->second.T, out->second_prior.T);
  ASSERT_EQ(out->inlier_mask.size(), s.inlier.size());
  int wrong = 0, marked = 0;
  for (std::size_t k = 0; k < s.inlier.size(); ++k) {
    marked += out->inlier_mask[k];
    wrong += (out->inlier_mask[k] != 0) != s.inlier[k];
  }
  EXPECT_EQ(out->inliers, marked);
  EXPECT_LE(wrong, 2);  // a random outlier pair lies near its epipolar line now and then
  EXPECT_GE(marked, 148);
}

TEST(FivePoint, RefinementNonePassesTheImuPriorWithTheMatchesWithinTheGate) {
  // refinement: none trusts the prior (the IMU's, 0.2 deg and 2 deg off here) and marks the
  // matches within prior_gate_px of its epipolar geometry: with 1 px noise nearly all true
  // matches, nearly no outlier pair
  Synthetic s0 = synthetic(300, 0.2, 1.0, RigidPose{});
  const RigidPose prior = perturbed(s0.p1, s0.p2, 0.2, 2);
  Synthetic s = synthetic(300, 0.2, 1.0, prior);
  auto r = NodeRunner::of<FivePoint>({{"refinement", "none"}, {"prior_gate_px", 4.0}});
  auto out = run(r, s.matches);
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->refined);
  EXPECT_EQ(r.counter("unrefined_by_choice"), 1);
  EXPECT_EQ(out->second.T, out->second_prior.T);
  const auto [true_kept, false_kept, n_true, marked] = mask_counts(s.inlier, out->inlier_mask);
  EXPECT_EQ(out->inliers, marked);
  EXPECT_GE(true_kept, 0.9 * n_true);
  EXPECT_LE(false_kept, 6);
  // a tighter gate keeps fewer: the gate is what decides
  auto tight = NodeRunner::of<FivePoint>({{"refinement", "none"}, {"prior_gate_px", 0.3}});
  auto out_tight = run(tight, s.matches);
  ASSERT_TRUE(out_tight);
  EXPECT_LT(out_tight->inliers, out->inliers / 2);
}

TEST(FivePoint, ImuAnchoredCorrectsWhatTheMatchesDetermine) {
  // Points 2-10 m away and a 0.42 m baseline determine the pose well: starting from a prior
  // 1 deg and 5 deg off, the anchored refinement moves most of the way to the truth.
  Synthetic s0 = synthetic(300, 0.2, 0.5, RigidPose{});
  const RigidPose prior = perturbed(s0.p1, s0.p2, 0.5, 3);
  Synthetic s = synthetic(300, 0.2, 0.5, prior);
  auto r = NodeRunner::of<FivePoint>({{"refinement", "imu_anchored"}, {"prior_gate_px", 8.0}});
  auto out = run(r, s.matches);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->refined) << "counters: " << r.counter("unrefined_too_few_inliers");
  const Errors before = errors(s.p1, s.p2, prior);
  const Errors e = errors(s.p1, s.p2, dfg::five_point::from_msg(out->second));
  EXPECT_LT(e.rot_deg, 0.3 * before.rot_deg) << before.rot_deg;
  EXPECT_LT(e.dir_deg, 0.3 * before.dir_deg) << before.dir_deg;
  EXPECT_NEAR((dfg::five_point::from_msg(out->second).t - s.p1.t).norm(), (prior.t - s.p1.t).norm(),
              1e-12);
}

TEST(FivePoint, ImuAnchoredHoldsThePriorWhereTheMatchesAreAmbiguous) {
  // Far points (40-60 m) and 2 px noise: the matches hardly tell a small rotation from a change
  // of the baseline direction. The robust five-point estimate may go anywhere there (the
  // evaluation measured up to 130 deg on the simulator, docs/evaluation.md); anchored to a
  // prior 0.3 deg and 3 deg off, the estimate stays near the prior and the truth.
  for (unsigned seed : {3u, 5u, 11u}) {
    SCOPED_TRACE(seed);
    Synthetic s0 = synthetic(200, 0.2, 2.0, RigidPose{}, seed, 40, 60, true);
    const RigidPose prior = perturbed(s0.p1, s0.p2, 0.3, 3);
    Synthetic s = synthetic(200, 0.2, 2.0, prior, seed, 40, 60, true);
    auto r = NodeRunner::of<FivePoint>(
        {{"refinement", "imu_anchored"}, {"pixel_sigma_px", 2.0}, {"prior_gate_px", 6.0}});
    auto out = run(r, s.matches);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->refined);
    const Errors e = errors(s.p1, s.p2, dfg::five_point::from_msg(out->second));
    EXPECT_LT(e.rot_deg, 0.6);
    EXPECT_LT(e.dir_deg, 8.0);
  }
}

TEST(FivePoint, BadInputPassesThePriorOrDropsNeverCrashes) {
  Synthetic s0 = synthetic(100, 0.0, 0.3, RigidPose{});
  auto r = NodeRunner::of<FivePoint>();
  r.rethrow(true);
  auto variant = [&](auto edit) {
    auto m = std::make_shared<Matches>(*s0.matches);
    auto f1 = std::make_shared<Features>(*m->first), f2 = std::make_shared<Features>(*m->second);
    auto k1 = std::make_shared<KeyImage>(*f1->key_image),
         k2 = std::make_shared<KeyImage>(*f2->key_image);
    f1->key_image = k1;
    f2->key_image = k2;
    edit(*m, *f1, *f2, *k1, *k2);
    m->first = f1;
    m->second = f2;
    return std::shared_ptr<const Matches>(m);
  };
  using M = Matches;
  using F = Features;
  using K = KeyImage;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // a single match, and none
  auto single = run(r, variant([](M& m, F&, F&, K&, K&) { m.matches.resize(1); }));
  auto none = run(r, variant([](M& m, F&, F&, K&, K&) { m.matches.clear(); }));
  // identical poses: no baseline to take the scale from
  auto same = run(r, variant([](M&, F&, F&, K& k1, K& k2) { k2.pose = k1.pose; }));
  // NaN in the prior
  auto nan_pose = run(r, variant([&](M&, F&, F&, K&, K& k2) { k2.pose.T.t.x = nan; }));
  auto nan_rot = run(r, variant([&](M&, F&, F&, K& k1, K&) { k1.pose.T.R[4] = nan; }));
  // a camera without focal length, an index outside the keypoints, no key image
  auto no_focal = run(r, variant([](M&, F&, F&, K&, K& k2) { k2.image.camera.fx = 0; }));
  auto bad_index = run(r, variant([](M& m, F&, F&, K&, K&) { m.matches[3].second = 100000; }));
  auto no_key = run(r, variant([](M&, F& f1, F&, K&, K&) { f1.key_image = nullptr; }));
  // every match the same point: degenerate for the five-point algorithm
  auto collapsed = run(r, variant([](M& m, F& f1, F& f2, K&, K&) {
                         for (auto& k : f1.keypoints) k = f1.keypoints[0];
                         for (auto& k : f2.keypoints) k = f2.keypoints[0];
                         (void)m;
                       }));
  for (const auto& out : {single, none, same, nan_pose, nan_rot, no_focal, collapsed}) {
    ASSERT_TRUE(out);
    EXPECT_FALSE(out->refined);
    EXPECT_EQ(std::memcmp(&out->second.T, &out->second_prior.T, sizeof(out->second.T)),
              0);  // NaN too
  }
  EXPECT_FALSE(bad_index) << "dropped";
  EXPECT_EQ(r.counter("unrefined_too_few_matches"), 2);
  EXPECT_EQ(r.counter("unrefined_no_baseline"), 1);
  EXPECT_EQ(r.counter("unrefined_bad_pose"), 2);
  EXPECT_EQ(r.counter("unrefined_bad_camera"), 1);
  EXPECT_FALSE(no_key) << "dropped";
  EXPECT_EQ(r.counter("dropped_bad_input"), 2);
  EXPECT_EQ(r.counter("errors"), 0);
  EXPECT_GE(r.counter("unrefined_degenerate") + r.counter("unrefined_too_few_inliers") +
                r.counter("unrefined_opencv_error"),
            1);
  EXPECT_EQ(r.counter("refined"), 0);
  // identical poses: nothing to triangulate, so no match is marked
  EXPECT_EQ(same->inliers, 0);
}

TEST(Plugin, LoadsThroughTheCatalogWithItsContract) {
  const std::string path = dfg::testing::plugin_file("five_point");
  if (path.empty()) GTEST_SKIP() << "plugin not built or DFG_PLUGIN_PATH not set (ctest sets it)";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(path))
      << (catalog.failures().empty() ? "" : catalog.failures()[0].reason);
  const dfg::NodeType* t = catalog.find("five_point");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
  ASSERT_NE(t->contract.find_input("matches"), nullptr);
  EXPECT_EQ(t->contract.find_input("matches")->type, "dfg.msg.Matches");
  ASSERT_NE(t->contract.find_output("relative_pose"), nullptr);
  EXPECT_EQ(t->contract.find_output("relative_pose")->type, "dfg.msg.RelativePose");
  Synthetic s0 = synthetic(200, 0.1, 0.0, RigidPose{});
  Synthetic s = synthetic(200, 0.1, 0.0, perturbed(s0.p1, s0.p2, 3, 10));
  auto r = NodeRunner::create(catalog, "five_point");
  auto out = run(r, s.matches);
  ASSERT_TRUE(out);
  EXPECT_TRUE(out->refined);
  EXPECT_LT(errors(s.p1, s.p2, dfg::five_point::from_msg(out->second)).rot_deg, 0.01);
}
