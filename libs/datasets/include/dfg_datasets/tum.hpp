#pragma once
// TUM RGB-D folders: rgb.txt (`timestamp filename`), or, where it is absent, the images in rgb/
// (.png, .jpg) named by their timestamps (seconds); groundtruth.txt (TUM format, the colour
// camera's pose) where present. A TUM folder does not say its camera's intrinsics: the caller
// passes them (TUM publishes one set per sensor: freiburg1, 2, 3), and load_tum() notes when they
// do not fit the images.
#include <array>
#include <string>
#include <vector>

#include "dfg_datasets/recording.hpp"

namespace dfg::datasets {

/// A note when a camera model cannot be the one that took its images (principal point far from
/// the image centre, or an implausible focal length); "" when it fits or the size is unknown.
std::string intrinsics_warning(const msg::CameraModel& camera);

/// Reads the folder's index; `notes` receives what was skipped and intrinsics_warning().
Recording load_tum(const std::string& folder, const std::array<double, 4>& intrinsics,
                   const std::array<double, 5>& distortion, const std::string& truth_file,
                   std::vector<std::string>& notes);

}  // namespace dfg::datasets
