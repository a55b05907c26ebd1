#pragma once
// A calibration file's intrinsics as the pipeline carries them: dfg::msg::CameraModel in every
// Image (key_image_gate undistorts with it; five_point and triangulator use fx fy cx cy).
#include <string>

#include "dfg_drivers/camera_calibration.hpp"
#include "dfg_msg/image.hpp"

namespace dfg::drivers {

// The camera model for images of width x height from `c`. A stream at another resolution of
// the same aspect ratio (the same sensor area, scaled) gets the intrinsics scaled
// (pixel-centre convention: c' = (c + 0.5) s - 0.5; the distortion works on normalized
// coordinates and stays). Throws std::runtime_error when the aspect ratio differs (a crop the
// file cannot describe), when K has a skew, or when distortion terms beyond k1 k2 p1 p2 k3
// are non-zero (CameraModel carries only those).
msg::CameraModel camera_model(const CameraCalibration& c, int width, int height);

}  // namespace dfg::drivers
