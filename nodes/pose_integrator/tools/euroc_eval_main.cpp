// pose_integrator_euroc_eval [static_duration_s] [gravity_norm] [oracle]: scores the raw kind of
// the pose integrator on the whole EuRoC V1_01_easy IMU log against the re-estimated ground truth
// and prints the README's tables (thesis table 6.1 and figure 6.5 forms). With a third
// argument "oracle" the ground truth's biases are subtracted from the IMU data first (and
// estimate_bias is off): not something the node can do, only a measure of how much of the drift the
// biases cause.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "euroc_eval.hpp"

using namespace dfg::pose_integrator::eval;

int main(int argc, char** argv) {
  const double static_s = argc > 1 ? std::atof(argv[1]) : 4.0;
  const double gnorm = argc > 2 ? std::atof(argv[2]) : 9.81;
  const std::string dir = euroc_dir();
  if (dir.empty()) {
    std::fprintf(stderr, "EuRoC excerpt not found under %s\n", data_dir().c_str());
    return 2;
  }
  const bool oracle = argc > 3 && std::string(argv[3]) == "oracle";
  auto imu = load_imu(dir + "/mav0/imu0/data.csv");
  if (oracle)
    imu = subtract_biases(imu, load_groundtruth_biases(dir + "/groundtruth/V1_01_easy.csv"));
  const auto gt = load_groundtruth(dir + "/groundtruth/V1_01_easy.csv");
  const Eigen::Matrix4d T_B_C = load_T_BS(dir + "/mav0/cam0/sensor.yaml");
  const auto gt_w = groundtruth_in_w(gt, T_B_C);
  const auto est = run_node(
      imu, T_B_C,
      {{"static_duration_s", static_s}, {"gravity_norm", gnorm}, {"estimate_bias", !oracle}});
  const dfg::Nanos t0 = gt_w.front().stamp, tm = motion_start(gt_w), tend = gt_w.back().stamp;
  std::printf(
      "IMU %zu messages, poses %zu; static_duration_s %.2f, gravity_norm %.3f; motion starts %.2f "
      "s after the first message%s\n\n",
      imu.size(), est.size(), static_s, gnorm, dfg::to_seconds(tm - t0),
      oracle ? "; ORACLE: ground-truth biases subtracted" : "");

  std::printf(
      "| window (from the first message) | GT poses | RMS transl. [m] | RMS rot. [rad] | max "
      "transl. [m] | final transl. [m] |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (double w : {5.0, 10.0, 30.0, 60.0, 0.0}) {
    const dfg::Nanos to = w > 0 ? tm + dfg::from_seconds(w) : tend;
    const Rms r = rms_error(est, gt_w, t0, to);
    const std::string name =
        w > 0
            ? "motion start + " + std::to_string(static_cast<int>(w)) + " s"
            : "whole log (" + std::to_string(static_cast<int>(dfg::to_seconds(tend - t0))) + " s)";
    std::printf("| %s | %d | %.4g | %.4g | %.4g | %.4g |\n", name.c_str(), r.n, r.trans, r.rot,
                r.max_trans, r.final_trans);
  }
  for (double w : {10.0, 30.0, 0.0}) {
    const dfg::Nanos to = w > 0 ? tm + dfg::from_seconds(w) : tend;
    std::printf(
        "\nRelative motion between key images selected on the ground truth by eq. 4.1, %s:\n\n",
        w > 0 ? ("motion start + " + std::to_string(static_cast<int>(w)) + " s").c_str()
              : "whole log");
    std::printf(
        "| B_min [m] | pairs | mean true length [m] | RMS transl. [m] | median transl. [m] | RMS "
        "rot. [rad] | median rot. [rad] |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (int b = 1; b <= 10; ++b) {
      const RelativeError e = relative_error(est, gt_w, 0.1 * b, t0, to);
      std::printf("| %.1f | %d | %.3f | %.4g | %.4g | %.4g | %.4g |\n", 0.1 * b, e.pairs,
                  e.mean_length, e.rms_trans, e.median_trans, e.rms_rot, e.median_rot);
    }
  }
  return 0;
}
