#include "euroc_eval.hpp"

#include <sys/stat.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dfg/testing.hpp"
#include "dfg_datasets/euroc.hpp"
#include "dfg_msg/pose.hpp"
#include "pose_integrator.hpp"

namespace dfg::pose_integrator::eval {

std::string data_dir() {
  if (const char* e = std::getenv("DFG_DATA"); e && *e) return e;
#ifdef DFG_SOURCE_DIR
  return std::string(DFG_SOURCE_DIR) + "/../shared/data";
#else
  return "../shared/data";
#endif
}

std::string euroc_dir() {
  const std::string d = data_dir() + "/euroc_v1_01_easy_micro";
  struct stat st {};
  if (stat((d + "/mav0/imu0/data.csv").c_str(), &st) != 0) return "";
  return d;
}

namespace {
std::vector<std::vector<double>> read_csv_numbers(const std::string& path,
                                                  std::vector<Nanos>& stamps) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream is(line);
    long long t = 0;
    is >> t;
    std::vector<double> v;
    double x;
    while (is >> x) v.push_back(x);
    stamps.push_back(static_cast<Nanos>(t));
    rows.push_back(std::move(v));
  }
  return rows;
}
}  // namespace

std::vector<ImuRow> load_imu(const std::string& path) {
  std::vector<Nanos> stamps;
  auto rows = read_csv_numbers(path, stamps);
  std::vector<ImuRow> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() < 6) throw std::runtime_error(path + ": short row");
    out.push_back(
        {stamps[i], {rows[i][0], rows[i][1], rows[i][2]}, {rows[i][3], rows[i][4], rows[i][5]}});
  }
  return out;
}

std::vector<StampedPose> load_groundtruth(const std::string& path) {
  std::vector<Nanos> stamps;
  auto rows = read_csv_numbers(path, stamps);
  std::vector<StampedPose> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];  // px py pz qw qx qy qz ...
    if (r.size() < 7) throw std::runtime_error(path + ": short row");
    StampedPose p;
    p.stamp = stamps[i];
    p.t = {r[0], r[1], r[2]};
    p.R = Eigen::Quaterniond(r[3], r[4], r[5], r[6]).normalized().toRotationMatrix();
    out.push_back(p);
  }
  return out;
}

std::vector<BiasRow> load_groundtruth_biases(const std::string& path) {
  std::vector<Nanos> stamps;
  auto rows = read_csv_numbers(path, stamps);
  std::vector<BiasRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];  // px py pz qw qx qy qz vx vy vz bwx bwy bwz bax bay baz
    if (r.size() < 16) throw std::runtime_error(path + ": no bias columns");
    out.push_back({stamps[i], {r[10], r[11], r[12]}, {r[13], r[14], r[15]}});
  }
  return out;
}

std::vector<ImuRow> subtract_biases(std::vector<ImuRow> rows, const std::vector<BiasRow>& biases) {
  if (biases.empty()) return rows;
  std::size_t j = 0;
  for (auto& r : rows) {
    while (j + 1 < biases.size() &&
           std::llabs(biases[j + 1].stamp - r.stamp) <= std::llabs(biases[j].stamp - r.stamp))
      ++j;
    r.gyro -= biases[j].gyro;
    r.accel -= biases[j].accel;
  }
  return rows;
}

Eigen::Matrix4d load_T_BS(const std::string& sensor_yaml) {
  const datasets::EurocSensor sensor = datasets::read_euroc_sensor(sensor_yaml);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T(r, c) = sensor.T_BS.R(r, c);
  T(0, 3) = sensor.T_BS.t.x, T(1, 3) = sensor.T_BS.t.y, T(2, 3) = sensor.T_BS.t.z;
  return T;
}

msg::Imu to_message(const ImuRow& row, const Eigen::Matrix4d& T_B_C) {
  msg::Imu m;
  m.stamp = row.stamp;
  m.kind = msg::Imu::Kind::kRaw;
  m.gyro = {row.gyro.x(), row.gyro.y(), row.gyro.z()};
  m.accel = {row.accel.x(), row.accel.y(), row.accel.z()};
  const Eigen::Matrix4d T_C_B = T_B_C.inverse();
  Eigen::Matrix3d R = T_C_B.topLeftCorner<3, 3>();
  // re-orthonormalise: the published T_BS is rounded
  Eigen::Quaterniond q(R);
  R = q.normalized().toRotationMatrix();
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.imu_to_camera.R.data()) = R;
  m.imu_to_camera.t = {T_C_B(0, 3), T_C_B(1, 3), T_C_B(2, 3)};
  return m;
}

std::vector<StampedPose> run_node(const std::vector<ImuRow>& rows, const Eigen::Matrix4d& T_B_C,
                                  Value::Map params, Nanos t_end) {
  auto r = testing::NodeRunner::of<PoseIntegrator>(std::move(params));
  std::vector<StampedPose> out;
  out.reserve(rows.size());
  std::size_t taken = 0;
  for (const auto& row : rows) {
    if (t_end != 0 && row.stamp > t_end) break;
    r.push("imu", to_message(row, T_B_C));
    if (++taken % 256 == 0) r.step();
  }
  r.step();
  for (const auto& p : r.outputs<msg::Pose>("pose")) {
    StampedPose s;
    s.stamp = p->stamp;
    s.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p->T.R.data());
    s.t = {p->T.t.x, p->T.t.y, p->T.t.z};
    out.push_back(s);
  }
  return out;
}

std::vector<StampedPose> groundtruth_in_w(const std::vector<StampedPose>& gt,
                                          const Eigen::Matrix4d& T_B_C) {
  std::vector<StampedPose> out;
  if (gt.empty()) return out;
  const Eigen::Matrix3d R_bc = T_B_C.topLeftCorner<3, 3>();
  const Eigen::Vector3d t_bc = T_B_C.topRightCorner<3, 1>();
  // camera pose in the Vicon frame R: R_RC = R_RB R_BC, c = p_RB + R_RB t_BC
  auto cam = [&](const StampedPose& b) {
    StampedPose c;
    c.stamp = b.stamp;
    c.R = b.R * R_bc;
    c.t = b.t + b.R * t_bc;
    return c;
  };
  const StampedPose c0 = cam(gt.front());
  for (const auto& b : gt) {
    StampedPose c = cam(b);
    StampedPose w;
    w.stamp = b.stamp;
    w.R = c0.R.transpose() * c.R;
    w.t = c0.R.transpose() * (c.t - c0.t);
    out.push_back(w);
  }
  return out;
}

bool interpolate(const std::vector<StampedPose>& track, Nanos t, StampedPose& out) {
  if (track.empty() || t < track.front().stamp || t > track.back().stamp) return false;
  auto it = std::lower_bound(track.begin(), track.end(), t,
                             [](const StampedPose& p, Nanos s) { return p.stamp < s; });
  if (it->stamp == t) {
    out = *it;
    return true;
  }
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double u = static_cast<double>(t - a.stamp) / static_cast<double>(b.stamp - a.stamp);
  out.stamp = t;
  out.t = (1 - u) * a.t + u * b.t;
  out.R = Eigen::Quaterniond(a.R).slerp(u, Eigen::Quaterniond(b.R)).toRotationMatrix();
  return true;
}

double rotation_angle(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  return Eigen::AngleAxisd(Ra.transpose() * Rb).angle();
}

Rms rms_error(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt_w,
              Nanos t_from, Nanos t_to) {
  Rms r;
  double st = 0, sr = 0;
  for (const auto& g : gt_w) {
    if (g.stamp < t_from || g.stamp > t_to) continue;
    StampedPose e;
    if (!interpolate(est, g.stamp, e)) continue;
    const double et = (e.t - g.t).norm();
    const double er = rotation_angle(e.R, g.R);
    st += et * et;
    sr += er * er;
    r.max_trans = std::max(r.max_trans, et);
    r.final_trans = et;
    ++r.n;
  }
  if (r.n > 0) {
    r.trans = std::sqrt(st / r.n);
    r.rot = std::sqrt(sr / r.n);
  }
  return r;
}

Nanos motion_start(const std::vector<StampedPose>& gt_w, double dist) {
  for (const auto& g : gt_w)
    if ((g.t - gt_w.front().t).norm() > dist) return g.stamp;
  return gt_w.empty() ? 0 : gt_w.back().stamp;
}

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
}  // namespace

RelativeError relative_error(const std::vector<StampedPose>& est,
                             const std::vector<StampedPose>& gt_w, double baseline, Nanos t_from,
                             Nanos t_to) {
  RelativeError out;
  out.baseline = baseline;
  std::vector<double> et, er;
  double len = 0;
  const StampedPose* key_gt = nullptr;
  StampedPose key_est;
  for (const auto& g : gt_w) {
    if (g.stamp < t_from || g.stamp > t_to) continue;
    StampedPose e;
    if (!interpolate(est, g.stamp, e)) continue;
    if (!key_gt) {
      key_gt = &g;
      key_est = e;
      continue;
    }
    const Eigen::Vector3d tc = key_gt->R.transpose() * (g.t - key_gt->t);  // eq. 4.1
    if (std::abs(tc.x()) <= baseline && std::abs(tc.y()) <= baseline) continue;
    // relative motions T_{i-1}^-1 T_i
    const Eigen::Matrix3d Rg = key_gt->R.transpose() * g.R;
    const Eigen::Vector3d tg = tc;
    const Eigen::Matrix3d Re = key_est.R.transpose() * e.R;
    const Eigen::Vector3d te = key_est.R.transpose() * (e.t - key_est.t);
    et.push_back((te - tg).norm());
    er.push_back(rotation_angle(Re, Rg));
    len += tg.norm();
    key_gt = &g;
    key_est = e;
  }
  out.pairs = static_cast<int>(et.size());
  if (out.pairs == 0) return out;
  double st = 0, sr = 0;
  for (std::size_t i = 0; i < et.size(); ++i) {
    st += et[i] * et[i];
    sr += er[i] * er[i];
  }
  out.rms_trans = std::sqrt(st / out.pairs);
  out.rms_rot = std::sqrt(sr / out.pairs);
  out.median_trans = median(et);
  out.median_rot = median(er);
  out.mean_length = len / out.pairs;
  return out;
}

}  // namespace dfg::pose_integrator::eval
