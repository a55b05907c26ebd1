// Fuzzes pose_integrator's IMU input through the node harness (dfg::testing::NodeRunner):
// a stream of IMU messages of any kind byte, with NaN, infinite, huge or tiny numbers, repeated,
// out-of-order and extreme stamps, and extrinsics that are not rotations, under parameters
// drawn from their declared ranges.
//
// The node's contract for bad input: a counted drop, never a crash, an exception out of
// process() or a sanitizer report; and every pose it publishes is finite with a rotation for R
// (downstream nodes take it as the camera pose).
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "dfg/testing.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/pose.hpp"
#include "fuzz_values.hpp"
#include "pose_integrator.hpp"

namespace {

bool pose_ok(const dfg::msg::Pose& p) {
  for (double r : p.T.R)
    if (!std::isfinite(r)) return false;
  if (!std::isfinite(p.T.t.x) || !std::isfinite(p.T.t.y) || !std::isfinite(p.T.t.z)) return false;
  const auto& R = p.T.R;  // rows of a rotation are unit length and orthogonal
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = R[3 * i] * R[3 * j] + R[3 * i + 1] * R[3 * j + 1] + R[3 * i + 2] * R[3 * j + 2];
      if (std::abs(d - (i == j ? 1.0 : 0.0)) > 1e-6) return false;
    }
  return true;
}

void set_vec(FuzzedDataProvider& in, dfg::msg::Vec3& v) {
  v = {dfg::fuzz::number(in), dfg::fuzz::number(in), dfg::fuzz::number(in)};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  dfg::Value::Map params;
  params["initial_offset"] = std::string(in.ConsumeBool() ? "angles" : "rotation");
  params["static_duration_s"] = in.ConsumeFloatingPointInRange<double>(0.01, 2.0);
  params["gravity_norm"] = in.ConsumeBool() ? 0.0 : 9.81;
  params["estimate_bias"] = in.ConsumeBool();
  params["max_dt_s"] = in.ConsumeFloatingPointInRange<double>(1e-6, 10.0);
  auto r = dfg::testing::NodeRunner::of<dfg::pose_integrator::PoseIntegrator>(params);
  r.start();
  dfg::Nanos last = 0;
  std::size_t seen = 0;
  while (in.remaining_bytes() > 0) {
    dfg::msg::Imu m;
    m.stamp = last = dfg::fuzz::stamp(in, last);
    const std::uint8_t kind = in.ConsumeIntegralInRange<std::uint8_t>(0, 3);  // 2, 3: unknown kinds
    m.kind = static_cast<dfg::msg::Imu::Kind>(kind);
    if (m.kind == dfg::msg::Imu::Kind::kNavdata) {
      m.rot_x = dfg::fuzz::number(in);
      m.rot_y = dfg::fuzz::number(in);
      m.rot_z = dfg::fuzz::number(in);
      m.v_x = dfg::fuzz::number(in);
      m.v_y = dfg::fuzz::number(in);
      m.v_z = dfg::fuzz::number(in);
    } else {
      set_vec(in, m.gyro);
      set_vec(in, m.accel);
      if (in.ConsumeBool()) {  // otherwise the identity: a valid extrinsic
        for (double& v : m.imu_to_camera.R) v = dfg::fuzz::number(in);
        set_vec(in, m.imu_to_camera.t);
      }
    }
    r.push("imu", m);
    r.step();
    const auto out = r.outputs<dfg::msg::Pose>("pose");
    for (; seen < out.size(); ++seen) {
      if (!pose_ok(*out[seen])) {
        const auto& p = *out[seen];
        std::fprintf(stderr, "pose at %lld is not a finite rigid transform: t (%g %g %g), R0 %g\n",
                     static_cast<long long>(p.stamp), p.T.t.x, p.T.t.y, p.T.t.z, p.T.R[0]);
        __builtin_trap();
      }
    }
  }
  r.stop();
  return 0;
}
