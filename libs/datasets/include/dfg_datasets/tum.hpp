#pragma once
// TUM RGB-D folders: rgb.txt (`timestamp filename`), or, where it is absent, the images in rgb/
// named by their timestamps (seconds); intrinsics and distortion come from parameters (TUM's
// published values); groundtruth.txt (TUM format, the colour camera's pose) where present.
#include <array>
#include <string>
#include <vector>

#include "dfg_datasets/recording.hpp"

namespace dfg::datasets {

Recording load_tum(const std::string& folder, const std::array<double, 4>& intrinsics,
                   const std::array<double, 5>& distortion, const std::string& truth_file,
                   std::vector<std::string>& notes);

}  // namespace dfg::datasets
