// The raw kind on the whole 145 s EuRoC V1_01_easy IMU log against the
// re-estimated ground truth, in the thesis' table 6.1 (RMS) and figure 6.5 (relative motion
// between key images, B_min 0.1 ... 1.0 m) forms. The README's tables come from
// pose_integrator_euroc_eval, which runs the same code (about 0.7 s, so it runs with the unit
// tests). Pure strapdown integration drifts without bound; the bounds are the measured values with
// a margin of 2, so that a regression (a wrong frame, a lost bias) fails while the honest drift
// passes.
#include <gtest/gtest.h>

#include <cstdio>

#include "euroc_eval.hpp"

namespace ev = dfg::pose_integrator::eval;
using dfg::from_seconds;

namespace {
struct Data {
  std::vector<ev::ImuRow> imu;
  std::vector<ev::StampedPose> gt_w;
  Eigen::Matrix4d T_B_C;
  std::string dir;
};
const Data* load() {
  static Data d;
  static bool done = false;
  if (!done) {
    done = true;
    d.dir = ev::euroc_dir();
    if (d.dir.empty()) return nullptr;
    d.imu = ev::load_imu(d.dir + "/mav0/imu0/data.csv");
    d.T_B_C = ev::load_T_BS(d.dir + "/mav0/cam0/sensor.yaml");
    d.gt_w =
        ev::groundtruth_in_w(ev::load_groundtruth(d.dir + "/groundtruth/V1_01_easy.csv"), d.T_B_C);
  }
  return d.dir.empty() ? nullptr : &d;
}
}  // namespace

TEST(EuRoCFull, WholeLogDriftsAsStrapdownDoesAndRotationStaysGood) {
  const Data* d = load();
  if (!d) GTEST_SKIP() << "EuRoC excerpt not found under " << ev::data_dir();
  const auto est = ev::run_node(d->imu, d->T_B_C, {{"static_duration_s", 4.0}});
  ASSERT_EQ(est.size(), d->imu.size());
  const dfg::Nanos t0 = d->gt_w.front().stamp, tm = ev::motion_start(d->gt_w),
                   te = d->gt_w.back().stamp;
  const ev::Rms r10 = ev::rms_error(est, d->gt_w, t0, tm + from_seconds(10));
  const ev::Rms r30 = ev::rms_error(est, d->gt_w, t0, tm + from_seconds(30));
  const ev::Rms all = ev::rms_error(est, d->gt_w, t0, te);
  std::printf(
      "RMS transl./rot.: motion+10 s %.3f m %.4f rad; motion+30 s %.2f m %.4f rad; whole %.1f m "
      "%.4f rad\n",
      r10.trans, r10.rot, r30.trans, r30.rot, all.trans, all.rot);
  EXPECT_EQ(all.n, static_cast<int>(d->gt_w.size()));
  EXPECT_LT(r10.trans, 1.8);   // measured 0.894
  EXPECT_LT(r30.trans, 40.0);  // 19.98
  EXPECT_LT(all.trans, 2500);  // 1214
  EXPECT_LT(r10.rot, 0.022);   // 0.0110
  EXPECT_LT(all.rot, 0.16);    // 0.0772
  for (int b = 1; b <= 10; ++b) {
    const ev::RelativeError e =
        ev::relative_error(est, d->gt_w, 0.1 * b, t0, tm + from_seconds(10));
    std::printf("B_min %.1f (motion+10 s): %d pairs, RMS %.3f m, %.4f rad\n", 0.1 * b, e.pairs,
                e.rms_trans, e.rms_rot);
  }
  const ev::RelativeError e01 = ev::relative_error(est, d->gt_w, 0.1, t0, tm + from_seconds(10));
  EXPECT_EQ(e01.pairs, 17);
  EXPECT_LT(e01.rms_trans, 0.42);  // 0.210
  EXPECT_LT(e01.rms_rot, 0.005);   // 0.00234
  const ev::RelativeError all01 = ev::relative_error(est, d->gt_w, 0.1, t0, te);
  EXPECT_GT(all01.pairs, 300);
  EXPECT_LT(all01.rms_rot, 0.003);  // 0.00131: rotation between key images stays good
}

TEST(EuRoCFull, WithGroundTruthBiasesTheDriftShrinksTenfold) {
  // Oracle: the re-estimated ground truth's biases subtracted, the node's estimate off. Shows
  // that the drift above comes from biases a static start cannot observe well enough.
  const Data* d = load();
  if (!d) GTEST_SKIP() << "EuRoC excerpt not found under " << ev::data_dir();
  const auto imu = ev::subtract_biases(
      d->imu, ev::load_groundtruth_biases(d->dir + "/groundtruth/V1_01_easy.csv"));
  const auto est =
      ev::run_node(imu, d->T_B_C, {{"static_duration_s", 4.0}, {"estimate_bias", false}});
  const ev::Rms all = ev::rms_error(est, d->gt_w, d->gt_w.front().stamp, d->gt_w.back().stamp);
  std::printf("oracle biases, whole log: %.1f m, %.4f rad\n", all.trans, all.rot);
  EXPECT_LT(all.trans, 170);  // 85.6
  EXPECT_LT(all.rot, 0.013);  // 0.0065
}
