// Cost of one IMU message: the node through the harness (queue, callback, publish of a Pose)
// and the bare integration step, for both kinds.
#include <benchmark/benchmark.h>

#include <cmath>

#include "altitude_filter.hpp"
#include "dfg/testing.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/scalar.hpp"
#include "navdata_integrator.hpp"
#include "pose_integrator.hpp"
#include "strapdown_integrator.hpp"

using namespace dfg;
using pose_integrator::PoseIntegrator;

namespace {
msg::Imu make(msg::Imu::Kind kind, std::int64_t i) {
  msg::Imu m;
  m.kind = kind;
  m.stamp = 1'000'000 + i * 5'000'000;  // 200 Hz
  const double s = 0.001 * static_cast<double>(i);
  m.rot_x = 0.1 * std::sin(s);
  m.rot_y = 0.05 * std::cos(s);
  m.rot_z = s;
  m.v_x = 1.0;
  m.v_y = 0.2;
  m.v_z = -0.1;
  m.gyro = {0.01, -0.02, 0.3 * std::sin(s)};
  m.accel = {0.1, 0.2, 9.81};
  return m;
}

void node_per_message(benchmark::State& st, msg::Imu::Kind kind) {
  auto r = testing::NodeRunner::of<PoseIntegrator>({{"static_duration_s", 0.05}});
  std::int64_t i = 0;
  for (int k = 0; k < 20; ++k) r.push("imu", make(kind, i++));  // past the static window
  r.step();
  for (auto _ : st) {
    r.push("imu", make(kind, i++));
    r.step();
    if (i % 4096 == 0) {
      st.PauseTiming();
      r.clear_outputs();  // the harness keeps every output
      st.ResumeTiming();
    }
  }
}
void BM_NodeNavdata(benchmark::State& st) { node_per_message(st, msg::Imu::Kind::kNavdata); }

// The same with altitude readings fused: one height message for every 8 IMU messages (25 Hz
// against 200 Hz), the cost per IMU message including its share of the readings.
void BM_NodeNavdataWithHeight(benchmark::State& st) {
  auto r = testing::NodeRunner::of<PoseIntegrator>();
  std::int64_t i = 0;
  r.push("imu", make(msg::Imu::Kind::kNavdata, i++));
  r.step();
  for (auto _ : st) {
    const msg::Imu m = make(msg::Imu::Kind::kNavdata, i++);
    if (i % 8 == 0) {
      msg::Scalar h;
      h.stamp = m.stamp;
      h.value = 1.0 + 0.01 * std::sin(0.1 * static_cast<double>(i));
      r.push("height", h);
    }
    r.push("imu", m);
    r.step();
    if (i % 4096 == 0) {
      st.PauseTiming();
      r.clear_outputs();
      st.ResumeTiming();
    }
  }
}

// The altitude filter alone: a prediction per IMU message and a reading every 8th.
void BM_BareAltitudeFilter(benchmark::State& st) {
  pose_integrator::AltitudeFilter f;
  std::int64_t i = 0;
  for (auto _ : st) {
    f.predict(0.001, 0.005);
    if (++i % 8 == 0) benchmark::DoNotOptimize(f.update(1.0 + 0.001 * static_cast<double>(i % 7)));
    benchmark::DoNotOptimize(f.z());
  }
}
void BM_NodeRaw(benchmark::State& st) { node_per_message(st, msg::Imu::Kind::kRaw); }

void BM_BareNavdataStep(benchmark::State& st) {
  pose_integrator::NavdataIntegrator n;
  std::int64_t i = 0;
  for (auto _ : st) {
    const msg::Imu m = make(msg::Imu::Kind::kNavdata, i++);
    n.add({m.stamp, m.rot_x, m.rot_y, m.rot_z, m.v_x, m.v_y, m.v_z});
    benchmark::DoNotOptimize(n.t());
  }
}

void BM_BareStrapdownStep(benchmark::State& st) {
  pose_integrator::StrapdownIntegrator n(0.05, 9.81, Eigen::Matrix3d::Identity(),
                                         Eigen::Vector3d::Zero());
  std::int64_t i = 0;
  for (auto _ : st) {
    const msg::Imu m = make(msg::Imu::Kind::kRaw, i++);
    pose_integrator::RawSample s;
    s.stamp = m.stamp;
    s.gyro = {m.gyro.x, m.gyro.y, m.gyro.z};
    s.accel = {m.accel.x, m.accel.y, m.accel.z};
    n.add(s);
    benchmark::DoNotOptimize(n.t_wc());
  }
}
}  // namespace

BENCHMARK(BM_NodeNavdata)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_NodeNavdataWithHeight)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_NodeRaw)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_BareAltitudeFilter)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_BareNavdataStep)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_BareStrapdownStep)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK_MAIN();
