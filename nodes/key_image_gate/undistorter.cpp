#include "undistorter.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace dfg::key_image_gate {

namespace {
bool same_model(const msg::CameraModel& a, const msg::CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 &&
         a.p2 == b.p2 && a.k3 == b.k3;
}
int cv_type(msg::Image::Encoding e) {
  switch (e) {
    case msg::Image::Encoding::kBgr8:
      return CV_8UC3;
    case msg::Image::Encoding::kDepth32F:
      return CV_32FC1;
    default:
      return CV_8UC1;
  }
}
}  // namespace

bool camera_valid(const msg::CameraModel& c, int w, int h) {
  for (double v : {c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2, c.k3})
    if (!std::isfinite(v)) return false;
  if (c.fx <= 0 || c.fy <= 0) return false;
  if ((c.width != 0 || c.height != 0) && (c.width != w || c.height != h)) return false;
  return true;
}

Undistorter::Entry& Undistorter::maps_for(const msg::CameraModel& cam, bool& built) {
  ++clock_;
  for (auto& e : cache_)
    if (same_model(e.in, cam)) {
      e.used = clock_;
      built = false;
      return e;
    }
  built = true;
  if (cache_.size() >= kMaxModels) {
    std::size_t lru = 0;
    for (std::size_t i = 1; i < cache_.size(); ++i)
      if (cache_[i].used < cache_[lru].used) lru = i;
    cache_.erase(cache_.begin() + static_cast<long>(lru));
  }
  Entry e;
  e.in = cam;
  e.used = clock_;
  const cv::Size size(cam.width, cam.height);
  const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << cam.k1, cam.k2, cam.p1, cam.p2, cam.k3);
  cv::Mat newK = cv::Mat(K).clone();
  if (mode_ == OutputIntrinsics::kOptimal)
    newK = cv::getOptimalNewCameraMatrix(K, D, size, alpha_, size);
  cv::initUndistortRectifyMap(K, D, cv::noArray(), newK, size, CV_16SC2, e.map1, e.map2);
  e.out = msg::CameraModel{};
  e.out.width = cam.width;
  e.out.height = cam.height;
  e.out.fx = newK.at<double>(0, 0);
  e.out.fy = newK.at<double>(1, 1);
  e.out.cx = newK.at<double>(0, 2);
  e.out.cy = newK.at<double>(1, 2);
  cache_.push_back(std::move(e));
  return cache_.back();
}

bool Undistorter::undistort(const msg::Image& in, msg::Image& out) {
  msg::CameraModel cam = in.camera;
  cam.width = in.width;
  cam.height = in.height;
  const int type = cv_type(in.encoding);
  const int row_bytes = in.width * msg::Image::channels(in.encoding);
  out.frame_id = in.frame_id;
  out.width = in.width;
  out.height = in.height;
  out.step = row_bytes;
  out.encoding = in.encoding;
  out.data.resize(static_cast<std::size_t>(row_bytes) * static_cast<std::size_t>(in.height));
  // const_cast: the header only reads the input buffer
  const cv::Mat src(in.height, in.width, type, const_cast<std::uint8_t*>(in.data.data()),
                    static_cast<std::size_t>(in.step));
  cv::Mat dst(in.height, in.width, type, out.data.data(), static_cast<std::size_t>(row_bytes));

  if (!cam.distorted() && mode_ == OutputIntrinsics::kSame) {
    src.copyTo(dst);
    out.camera = cam;
    return false;
  }
  bool built = false;
  Entry& e = maps_for(cam, built);
  const int interp =
      in.encoding == msg::Image::Encoding::kDepth32F ? cv::INTER_NEAREST : cv::INTER_LINEAR;
  cv::remap(src, dst, e.map1, e.map2, interp, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  out.camera = e.out;
  return built;
}

}  // namespace dfg::key_image_gate
