#include "dfg_datasets/tum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace fs = std::filesystem;

namespace dfg::datasets {

std::string intrinsics_warning(const msg::CameraModel& c) {
  if (c.width <= 0 || c.height <= 0) return "";
  // A camera's principal point lies near its image centre (TUM's cameras: within 4 %); one far
  // off says that the intrinsics belong to another camera or another resolution.
  const double du = std::abs(c.cx - (c.width - 1) / 2.0) / c.width;
  const double dv = std::abs(c.cy - (c.height - 1) / 2.0) / c.height;
  // A focal length outside 0.3..3 image widths is no camera a drone carries.
  const bool focal_off =
      c.fx < 0.3 * c.width || c.fx > 3.0 * c.width || c.fy < 0.3 * c.width || c.fy > 3.0 * c.width;
  if (du <= 0.15 && dv <= 0.15 && !focal_off) return "";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "the intrinsics (fx %.1f, fy %.1f, cx %.1f, cy %.1f) do not fit the %dx%d images "
                "(principal point %.0f%%/%.0f%% of the size from the centre, focal %.2f widths): "
                "are they for this camera and this resolution?",
                c.fx, c.fy, c.cx, c.cy, c.width, c.height, 100 * du, 100 * dv, c.fx / c.width);
  return buf;
}

Recording load_tum(const std::string& folder, const std::array<double, 4>& K,
                   const std::array<double, 5>& D, const std::string& truth_file,
                   std::vector<std::string>& notes) {
  const fs::path root(folder);
  if (!fs::is_directory(root))
    throw std::runtime_error("TUM dataset folder '" + folder + "' does not exist");
  Recording rec;
  rec.format = "tum";
  rec.folder = folder;
  rec.encoding = msg::Image::Encoding::kBgr8;
  rec.camera.fx = K[0], rec.camera.fy = K[1], rec.camera.cx = K[2], rec.camera.cy = K[3];
  rec.camera.k1 = D[0], rec.camera.k2 = D[1], rec.camera.p1 = D[2], rec.camera.p2 = D[3],
  rec.camera.k3 = D[4];

  std::vector<ImageRecord> listed;
  const fs::path list = root / "rgb.txt";
  if (std::ifstream in{list}) {
    std::string line;
    int ln = 0;
    while (std::getline(in, line)) {
      ++ln;
      if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
        continue;
      auto f = split_fields(line, ' ');
      auto t = f.size() >= 2 ? parse_seconds(f[0]) : std::nullopt;
      if (!t)
        throw std::runtime_error(list.string() + ":" + std::to_string(ln) +
                                 ": expected 'timestamp filename'");
      listed.push_back({*t, (root / f[1]).string()});
    }
  } else if (fs::is_directory(root / "rgb")) {
    notes.push_back(list.string() +
                    " is absent: images taken from rgb/, stamped by their file names");
    for (const auto& e : fs::directory_iterator(root / "rgb")) {
      // the formats rgb.txt lists in TUM's sequences and in sequences converted to TUM's layout
      const std::string ext = e.path().extension().string();
      if (ext != ".png" && ext != ".jpg" && ext != ".jpeg") continue;
      auto t = parse_seconds(e.path().stem().string());
      if (!t) {
        notes.push_back(e.path().string() + ": file name is not a timestamp, skipped");
        continue;
      }
      listed.push_back({*t, e.path().string()});
    }
    std::sort(listed.begin(), listed.end(),
              [](const ImageRecord& a, const ImageRecord& b) { return a.stamp < b.stamp; });
  } else {
    throw std::runtime_error("TUM dataset folder '" + folder + "' has neither rgb.txt nor rgb/");
  }
  bool have_last = false;
  Nanos last = 0;
  for (const auto& r : listed) {
    if (have_last && r.stamp <= last) {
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
  // image size from the first readable image (rgb.txt does not say)
  for (const auto& r : rec.images) {
    cv::Mat m = cv::imread(r.path, cv::IMREAD_UNCHANGED);
    if (!m.empty()) {
      rec.camera.width = m.cols;
      rec.camera.height = m.rows;
      break;
    }
  }
  if (std::string w = intrinsics_warning(rec.camera); !w.empty()) notes.push_back(w);
  fs::path gt = truth_file.empty() ? root / "groundtruth.txt"
                                   : (fs::path(truth_file).is_absolute() ? fs::path(truth_file)
                                                                         : root / truth_file);
  if (fs::exists(gt)) {
    rec.truth = read_tum_trajectory(gt.string());
    rec.truth_file = gt.string();
  } else if (!truth_file.empty()) {
    throw std::runtime_error("ground-truth file '" + gt.string() + "' does not exist");
  } else {
    notes.push_back("no groundtruth.txt in " + folder + ": no ground truth");
  }
  return rec;
}

}  // namespace dfg::datasets
