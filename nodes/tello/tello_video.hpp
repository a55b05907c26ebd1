#pragma once
// The Tello's camera: its H.264 stream (UDP, port 11111 after `streamon`, Annex-B in datagrams of
// up to 1460 bytes) decoded into stamped images with the calibration's camera model.
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dfg/time.hpp"
#include "dfg_drivers/camera_calibration.hpp"
#include "dfg_drivers/h264_decoder.hpp"
#include "dfg_drivers/sockets.hpp"
#include "dfg_msg/image.hpp"

namespace dfg::tello {

class TelloVideo {
 public:
  struct Settings {
    std::string bind_ip = "0.0.0.0";
    int port = 11111;
    bool gray = true;
    std::optional<drivers::CameraCalibration> calibration;  // none: images carry no camera model
    Nanos latency = 0;  // subtracted from the receive time (camera to datagram, if measured)
    std::string frame_id = "camera";
    std::string record_path;  // non-empty: the raw H.264 stream is also written there
    double scale = 1.0;       // frames resized by this (INTER_AREA), intrinsics scaled with them
  };

  // Throws std::runtime_error when the calibration cannot become the pipeline's camera model.
  explicit TelloVideo(Settings s);

  // Binds the video port (and opens the recording); the error text, empty on success.
  std::string open();
  void close();
  bool is_open() const { return socket_.is_open(); }
  int local_port() const { return socket_.local_port(); }

  // Reads every waiting datagram (received at `now`) and appends the frames they completed.
  // Returns how many datagrams were read.
  int poll(Nanos now, std::vector<msg::Image>& images);

  std::uint64_t decode_errors() const { return decoder_.decode_errors(); }
  std::uint64_t frames_skipped() const { return decoder_.frames_skipped(); }
  // Frames whose size the calibration cannot describe (another aspect ratio); the reason is in
  // size_error(), set at the first one.
  std::uint64_t dropped_size() const { return dropped_size_; }
  // Frames dropped because another one has their stamp (read in the same poll).
  std::uint64_t bunched() const { return bunched_; }
  const std::string& size_error() const { return size_error_; }

 private:
  Settings s_;
  drivers::UdpSocket socket_;
  std::ofstream record_;
  drivers::H264Decoder decoder_;
  std::vector<std::uint8_t> buffer_;
  int model_width_ = -1, model_height_ = -1;  // size the camera model was made for
  std::optional<msg::CameraModel> model_;     // for that size; none: size mismatch
  std::uint64_t dropped_size_ = 0;
  std::uint64_t bunched_ = 0;
  Nanos last_published_ = std::numeric_limits<Nanos>::min();
  std::string size_error_;
};

}  // namespace dfg::tello
