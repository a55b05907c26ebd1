#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dfg/message.hpp"

namespace dfg::msg {

/// Pinhole camera with radial-tangential distortion (OpenCV's k1 k2 p1 p2 k3 order).
struct CameraModel {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool distorted() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
};

/// A camera frame. `data` holds `height` rows of `step` bytes.
struct Image : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.Image";
  enum class Encoding : std::uint8_t { kGray8 = 0, kBgr8 = 1, kDepth32F = 2 };
  std::string frame_id;
  std::int32_t width = 0, height = 0, step = 0;
  Encoding encoding = Encoding::kGray8;
  std::vector<std::uint8_t> data;
  CameraModel camera;

  static int channels(Encoding e) {
    return e == Encoding::kBgr8 ? 3 : e == Encoding::kDepth32F ? 4 : 1;
  }
  /// True when the buffer is as large as width, height, step and encoding say. (The row size
  /// is computed in 64 bits: width * channels overflows int for widths above 2^29.)
  bool consistent() const {
    return width > 0 && height > 0 &&
           std::int64_t{step} >= std::int64_t{width} * channels(encoding) &&
           data.size() >= static_cast<std::size_t>(step) * static_cast<std::size_t>(height);
  }
};

}  // namespace dfg::msg
