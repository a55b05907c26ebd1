#include "dfg_datasets/euroc.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace dfg::datasets {

namespace {

YAML::Node read_yaml(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot read");
  std::stringstream ss;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind('%', 0) != 0) ss << line << '\n';  // EuRoC's "%YAML:1.0" is OpenCV's, not YAML's
  try {
    return YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(p.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

std::vector<double> numbers(const YAML::Node& n, std::size_t count, const fs::path& file,
                            const char* what) {
  if (!n || !n.IsSequence() || n.size() != count)
    throw std::runtime_error(file.string() + ": '" + what + "' must be a list of " +
                             std::to_string(count) + " numbers");
  std::vector<double> v;
  for (std::size_t i = 0; i < count; ++i) v.push_back(n[i].as<double>());
  return v;
}

}  // namespace

EurocSensor read_euroc_sensor(const std::string& path) {
  const fs::path sensor(path);
  YAML::Node y = read_yaml(sensor);
  auto res = numbers(y["resolution"], 2, sensor, "resolution");
  auto in = numbers(y["intrinsics"], 4, sensor, "intrinsics");
  auto dist = numbers(y["distortion_coefficients"], 4, sensor, "distortion_coefficients");
  if (y["distortion_model"] && y["distortion_model"].as<std::string>() != "radial-tangential")
    throw std::runtime_error(sensor.string() + ": distortion_model '" +
                             y["distortion_model"].as<std::string>() +
                             "' is not supported (radial-tangential only)");
  auto T = numbers(y["T_BS"]["data"], 16, sensor, "T_BS.data");
  EurocSensor out;
  out.camera.width = static_cast<int>(res[0]);
  out.camera.height = static_cast<int>(res[1]);
  out.camera.fx = in[0], out.camera.fy = in[1], out.camera.cx = in[2], out.camera.cy = in[3];
  out.camera.k1 = dist[0], out.camera.k2 = dist[1], out.camera.p1 = dist[2],
  out.camera.p2 = dist[3];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.T_BS.R(r, c) = T[static_cast<std::size_t>(r * 4 + c)];
  }
  out.T_BS.t = {T[3], T[7], T[11]};
  return out;
}

Recording load_euroc(const std::string& folder, const std::string& camera,
                     const std::string& truth_file, std::vector<std::string>& notes) {
  const fs::path root(folder);
  if (!fs::is_directory(root))
    throw std::runtime_error("EuRoC dataset folder '" + folder + "' does not exist");
  const fs::path mav = root / "mav0";
  const fs::path cam = mav / camera;
  if (!fs::is_directory(cam))
    throw std::runtime_error("EuRoC dataset '" + folder + "': no camera folder '" + cam.string() +
                             "'");
  Recording rec;
  rec.format = "euroc";
  rec.folder = folder;
  rec.encoding = msg::Image::Encoding::kGray8;

  // calibration
  const EurocSensor sensor = read_euroc_sensor((cam / "sensor.yaml").string());
  rec.camera = sensor.camera;
  rec.T_CI = sensor.T_BS.inverse();  // IMU = body frame (imu0's T_BS is the identity)

  // images
  const fs::path csv = cam / "data.csv";
  std::ifstream ic(csv);
  if (!ic) throw std::runtime_error(csv.string() + ": cannot read the image list");
  std::string line;
  int ln = 0;
  Nanos last = 0;
  bool have_last = false;
  while (std::getline(ic, line)) {
    ++ln;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    auto f = split_fields(line, ',');
    if (f.size() < 2)
      throw std::runtime_error(csv.string() + ":" + std::to_string(ln) +
                               ": expected 'timestamp,filename'");
    ImageRecord r;
    try {
      r.stamp = std::stoll(f[0]);
    } catch (const std::exception&) {
      throw std::runtime_error(csv.string() + ":" + std::to_string(ln) + ": bad timestamp '" +
                               f[0] + "'");
    }
    r.path = (cam / "data" / f[1]).string();
    if (have_last && r.stamp <= last) {
      notes.push_back(csv.string() + ":" + std::to_string(ln) +
                      ": stamp not after the previous one, row skipped");
      ++rec.skipped_rows;
      continue;
    }
    last = r.stamp;
    have_last = true;
    if (fs::exists(r.path))
      rec.images.push_back(r);
    else
      rec.missing.push_back(r);
  }

  // IMU
  const fs::path imu = mav / "imu0" / "data.csv";
  if (std::ifstream ii{imu}) {
    ln = 0;
    while (std::getline(ii, line)) {
      ++ln;
      if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
        continue;
      auto f = split_fields(line, ',');
      if (f.size() < 7)
        throw std::runtime_error(imu.string() + ":" + std::to_string(ln) + ": expected 7 columns");
      ImuRecord r;
      try {
        r.stamp = std::stoll(f[0]);
        r.gyro = {std::stod(f[1]), std::stod(f[2]), std::stod(f[3])};
        r.accel = {std::stod(f[4]), std::stod(f[5]), std::stod(f[6])};
      } catch (const std::exception&) {
        throw std::runtime_error(imu.string() + ":" + std::to_string(ln) + ": malformed row");
      }
      if (!rec.imu.empty() && r.stamp <= rec.imu.back().stamp) {
        ++rec.skipped_rows;
        continue;
      }
      rec.imu.push_back(r);
    }
  } else {
    notes.push_back("no IMU file " + imu.string());
  }

  // ground truth
  fs::path gt;
  if (!truth_file.empty()) {
    gt = fs::path(truth_file).is_absolute() ? fs::path(truth_file) : root / truth_file;
    if (!fs::exists(gt))
      throw std::runtime_error("ground-truth file '" + gt.string() + "' does not exist");
  } else if (fs::exists(mav / "state_groundtruth_estimate0" / "data.csv")) {
    gt = mav / "state_groundtruth_estimate0" / "data.csv";
  } else if (fs::is_directory(root / "groundtruth")) {
    std::vector<fs::path> csvs, txts;
    for (const auto& e : fs::directory_iterator(root / "groundtruth")) {
      if (e.path().extension() == ".csv") csvs.push_back(e.path());
      if (e.path().extension() == ".txt") txts.push_back(e.path());
    }
    std::sort(csvs.begin(), csvs.end());
    std::sort(txts.begin(), txts.end());
    if (!csvs.empty())
      gt = csvs.front();
    else if (!txts.empty())
      gt = txts.front();
  }
  if (!gt.empty()) {
    Trajectory body = gt.extension() == ".txt" ? read_tum_trajectory(gt.string())
                                               : read_euroc_groundtruth(gt.string());
    for (auto& p : body.poses) {  // world_T_body -> world_T_camera
      Rigid T_RB{to_matrix(p.q), p.p};
      Rigid T_RC = T_RB * sensor.T_BS;
      rec.truth.poses.push_back({p.stamp, T_RC.t, to_quat(T_RC.R)});
    }
    rec.truth_file = gt.string();
    rec.truth.skipped = body.skipped;
  } else {
    notes.push_back("no ground truth found in " + folder);
  }
  return rec;
}

}  // namespace dfg::datasets
