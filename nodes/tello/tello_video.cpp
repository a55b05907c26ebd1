#include "tello_video.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "dfg_drivers/camera_model.hpp"
#include "dfg_drivers/image_message.hpp"

namespace dfg::tello {

TelloVideo::TelloVideo(Settings s)
    : s_(std::move(s)), decoder_(s_.gray), buffer_(65536) {  // a UDP datagram is at most 64 KiB
  if (s_.calibration) {
    // Refused here, at graph start, rather than at the first frame.
    drivers::camera_model(*s_.calibration, s_.calibration->width, s_.calibration->height);
  }
}

std::string TelloVideo::open() {
  std::string e = socket_.open(s_.bind_ip, s_.port);
  // 30 frames/s of up to ~40 kB key frames: room for a few frames if a poll comes late.
  if (e.empty()) socket_.set_receive_buffer(1 << 20);
  if (e.empty() && !s_.record_path.empty()) {
    record_.open(s_.record_path, std::ios::binary | std::ios::trunc);
    if (!record_) e = "cannot write the video recording '" + s_.record_path + "'";
  }
  return e;
}

void TelloVideo::close() {
  socket_.close();
  if (record_.is_open()) record_.close();
}

int TelloVideo::poll(Nanos now, std::vector<msg::Image>& images) {
  int datagrams = 0;
  for (;;) {
    const long n = socket_.receive(buffer_.data(), buffer_.size());
    if (n < 0) break;
    ++datagrams;
    if (record_.is_open()) record_.write(reinterpret_cast<const char*>(buffer_.data()), n);
    decoder_.feed(buffer_.data(), static_cast<std::size_t>(n), now);
  }
  cv::Mat frame;
  std::int64_t received = 0;
  const std::size_t first = images.size();
  while (decoder_.next_frame(frame, received)) {
    if (s_.scale != 1.0) {
      cv::Mat small;
      const cv::Size size(static_cast<int>(std::lround(frame.cols * s_.scale)),
                          static_cast<int>(std::lround(frame.rows * s_.scale)));
      cv::resize(frame, small, size, 0, 0, cv::INTER_AREA);  // area averaging: no aliasing
      frame = small;
    }
    if (frame.cols != model_width_ || frame.rows != model_height_) {
      model_width_ = frame.cols;
      model_height_ = frame.rows;
      model_ = msg::CameraModel{};  // no calibration: an empty model (fx 0)
      if (s_.calibration) {
        try {
          model_ = drivers::camera_model(*s_.calibration, frame.cols, frame.rows);
        } catch (const std::runtime_error& e) {
          model_.reset();
          if (size_error_.empty()) size_error_ = e.what();
        }
      }
    }
    if (!model_) {
      ++dropped_size_;
      continue;
    }
    // A frame that began in the same datagram as the one before has no stamp of its own.
    if (received == drivers::H264Decoder::kNoStamp) received = now;
    // Frames whose first datagrams came in one poll (a late poll) share its time, and stamps
    // must increase (key_image_gate drops the others). Of such frames decoded in one poll the
    // last, which arrived nearest to that time, is kept; one whose stamp a frame published by an
    // earlier poll already has is dropped.
    const Nanos stamp = received - s_.latency;
    if (stamp <= last_published_) {
      ++bunched_;
      continue;
    }
    if (images.size() > first && images.back().stamp >= stamp) {
      images.pop_back();
      ++bunched_;
    }
    images.push_back(drivers::image_message(frame, stamp, *model_, s_.frame_id));
  }
  if (images.size() > first) last_published_ = images.back().stamp;
  return datagrams;
}

}  // namespace dfg::tello
