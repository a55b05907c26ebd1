#include "dfg_drivers/image_message.hpp"

#include <stdexcept>

namespace dfg::drivers {

msg::Image image_message(const cv::Mat& frame, std::int64_t stamp, const msg::CameraModel& camera,
                         const std::string& frame_id) {
  if (frame.empty()) throw std::invalid_argument("image_message: empty frame");
  if (frame.type() != CV_8UC1 && frame.type() != CV_8UC3) {
    throw std::invalid_argument("image_message: frame must be CV_8UC1 or CV_8UC3 (BGR)");
  }
  msg::Image m;
  m.stamp = stamp;
  m.frame_id = frame_id;
  m.width = frame.cols;
  m.height = frame.rows;
  m.encoding = frame.channels() == 1 ? msg::Image::Encoding::kGray8 : msg::Image::Encoding::kBgr8;
  m.step = frame.cols * frame.channels();
  m.data.resize(static_cast<std::size_t>(m.step) * static_cast<std::size_t>(m.height));
  cv::Mat packed(frame.rows, frame.cols, frame.type(), m.data.data(),
                 static_cast<std::size_t>(m.step));
  frame.copyTo(packed);
  m.camera = camera;
  return m;
}

}  // namespace dfg::drivers
