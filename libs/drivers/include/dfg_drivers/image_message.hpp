#pragma once
// A decoded camera frame as the pipeline's image message.
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "dfg_msg/image.hpp"

namespace dfg::drivers {

// CV_8UC1 -> kGray8, CV_8UC3 (BGR) -> kBgr8, rows packed (step = width * channels). Throws
// std::invalid_argument for another type or an empty frame.
msg::Image image_message(const cv::Mat& frame, std::int64_t stamp, const msg::CameraModel& camera,
                         const std::string& frame_id = "camera");

}  // namespace dfg::drivers
