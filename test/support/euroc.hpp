#pragma once
// Test helpers: the EuRoC V1_01 micro excerpt (../shared/data) as key images and features.
// Shared by the vision nodes' tests (test/support is on every node test's include path); nodes
// themselves share no code.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dfg_datasets/euroc.hpp"
#include "dfg_msg/vision.hpp"

namespace euroc {

inline std::string data_dir() {
  if (const char* d = std::getenv("DFG_DATA")) return d;
  return std::string(DFG_SOURCE_DIR) + "/../shared/data";
}
inline std::string root() { return data_dir() + "/euroc_v1_01_easy_micro"; }
inline bool available() { return std::filesystem::exists(root() + "/mav0/cam0/sensor.yaml"); }

struct Camera {
  cv::Matx33d K;
  std::vector<double> D;  // k1 k2 p1 p2
  cv::Matx44d T_BS;       // camera -> body
  int width = 0, height = 0;
};

inline Camera load_camera(int index) {
  const dfg::datasets::EurocSensor s = dfg::datasets::read_euroc_sensor(
      root() + "/mav0/cam" + std::to_string(index) + "/sensor.yaml");
  Camera c;
  c.D = {s.camera.k1, s.camera.k2, s.camera.p1, s.camera.p2};
  c.T_BS = cv::Matx44d::eye();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.T_BS(r, k) = s.T_BS.R(r, k);
  c.T_BS(0, 3) = s.T_BS.t.x, c.T_BS(1, 3) = s.T_BS.t.y, c.T_BS(2, 3) = s.T_BS.t.z;
  c.K = cv::Matx33d(s.camera.fx, 0, s.camera.cx, 0, s.camera.fy, s.camera.cy, 0, 0, 1);
  c.width = s.camera.width;
  c.height = s.camera.height;
  return c;
}

/// Undistorted with the same intrinsics (the undistorted camera keeps K, no distortion).
inline cv::Mat undistort(const cv::Mat& raw, const Camera& c) {
  cv::Mat out;
  cv::undistort(raw, out, c.K, c.D, c.K);
  return out;
}

inline dfg::msg::Pose pose(const cv::Matx44d& T_w_c, dfg::Nanos stamp) {
  dfg::msg::Pose p;
  p.stamp = stamp;
  for (int i = 0; i < 9; ++i) p.T.R[static_cast<std::size_t>(i)] = T_w_c(i / 3, i % 3);
  p.T.t = {T_w_c(0, 3), T_w_c(1, 3), T_w_c(2, 3)};
  return p;
}

inline std::shared_ptr<const dfg::msg::KeyImage> key_image(const cv::Mat& und, const Camera& c,
                                                           const cv::Matx44d& T_w_c,
                                                           dfg::Nanos stamp, std::uint64_t index) {
  auto k = std::make_shared<dfg::msg::KeyImage>();
  k->stamp = stamp;
  k->index = index;
  auto& im = k->image;
  im.stamp = stamp;
  im.width = und.cols;
  im.height = und.rows;
  im.step = und.cols;
  im.encoding = dfg::msg::Image::Encoding::kGray8;
  im.data.assign(und.data, und.data + und.total());
  im.camera.width = und.cols;
  im.camera.height = und.rows;
  im.camera.fx = c.K(0, 0);
  im.camera.fy = c.K(1, 1);
  im.camera.cx = c.K(0, 2);
  im.camera.cy = c.K(1, 2);
  k->pose = pose(T_w_c, stamp);
  return k;
}

/// SIFT features computed here with OpenCV (not by the sift node: tests of one node use no other).
inline dfg::msg::Features features(const std::shared_ptr<const dfg::msg::KeyImage>& k, int n,
                                   const char* kind = "sift") {
  const cv::Mat img(k->image.height, k->image.width, CV_8U,
                    const_cast<std::uint8_t*>(k->image.data.data()));
  cv::Ptr<cv::Feature2D> det;
  if (std::string(kind) == "orb")
    det = cv::ORB::create(n);
  else
    det = cv::SIFT::create(n);
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  det->detectAndCompute(img, cv::noArray(), kp, desc);
  dfg::msg::Features f;
  f.stamp = k->stamp;
  f.key_image = k;
  f.descriptor_size = desc.cols;
  f.descriptor_type = desc.type() == CV_8U ? dfg::msg::Features::DescriptorType::kBinary
                                           : dfg::msg::Features::DescriptorType::kFloat32;
  for (const auto& p : kp)
    f.keypoints.push_back({p.pt.x, p.pt.y, p.size, p.angle, p.response, p.octave});
  if (desc.type() == CV_8U)
    f.descriptors_u8.assign(desc.data, desc.data + desc.total());
  else
    f.descriptors_f32.assign(desc.ptr<float>(), desc.ptr<float>() + desc.total());
  return f;
}

/// cam1 relative to cam0 of the same instant: X_c0 = T * X_c1 (the pose of cam1 when W = cam0).
inline cv::Matx44d T_c0_c1(const Camera& c0, const Camera& c1) { return c0.T_BS.inv() * c1.T_BS; }

inline std::string cam_image(int cam, const std::string& stamp) {
  return root() + "/mav0/cam" + std::to_string(cam) + "/data/" + stamp + ".png";
}

/// Ratio test (0.7) + back-matching with cv::BFMatcher, as the matcher node does it.
inline std::vector<dfg::msg::Match> match(const dfg::msg::Features& a,
                                          const dfg::msg::Features& b) {
  const cv::Mat A(static_cast<int>(a.keypoints.size()), 128, CV_32F,
                  const_cast<float*>(a.descriptors_f32.data()));
  const cv::Mat B(static_cast<int>(b.keypoints.size()), 128, CV_32F,
                  const_cast<float*>(b.descriptors_f32.data()));
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> ab, ba;
  bf.knnMatch(A, B, ab, 2);
  bf.knnMatch(B, A, ba, 2);
  std::map<int, int> back;
  for (const auto& m : ba)
    if (m.size() == 2 && m[0].distance < 0.7f * m[1].distance) back[m[0].queryIdx] = m[0].trainIdx;
  std::vector<dfg::msg::Match> out;
  for (const auto& m : ab) {
    if (m.size() < 2 || !(m[0].distance < 0.7f * m[1].distance)) continue;
    auto it = back.find(m[0].trainIdx);
    if (it != back.end() && it->second == m[0].queryIdx)
      out.push_back({m[0].queryIdx, m[0].trainIdx, m[0].distance});
  }
  return out;
}

/// world_T_body from the original EuRoC ground truth (TUM format, seconds), nearest row to `ns`.
inline cv::Matx44d ground_truth(std::int64_t ns) {
  std::ifstream in(root() + "/groundtruth/V1_01_easy_original.txt");
  std::string line;
  double best = 1e9;
  cv::Matx44d T = cv::Matx44d::eye();
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double ts, x, y, z, qx, qy, qz, qw;
    ss >> ts >> x >> y >> z >> qx >> qy >> qz >> qw;
    const double dt = std::abs(ts - static_cast<double>(ns) * 1e-9);
    if (dt >= best) continue;
    best = dt;
    const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    qx /= n, qy /= n, qz /= n, qw /= n;
    T = cv::Matx44d(1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw),
                    x, 2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz),
                    2 * (qy * qz - qx * qw), y, 2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw),
                    1 - 2 * (qx * qx + qy * qy), z, 0, 0, 0, 1);
  }
  if (best > 1e-4) return cv::Matx44d::zeros();  // no row within 0.1 ms
  return T;
}

}  // namespace euroc
