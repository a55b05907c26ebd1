#pragma once
// EuRoC MAV folders (ASL layout): mav0/<camera>/data.csv + data/*.png + sensor.yaml (intrinsics,
// radial-tangential distortion, T_BS), mav0/imu0/data.csv, and a ground truth: the EuRoC CSV
// (mav0/state_groundtruth_estimate0/data.csv, else the first groundtruth/*.csv, else a TUM-format
// groundtruth/*.txt), world_T_body, turned into camera poses with the camera's T_BS.
#include <string>
#include <vector>

#include "recording.hpp"

namespace dfg::drone_source {

/// Reads the folder's index (no image is decoded). `camera` is "cam0" or "cam1"; `truth_file`
/// ("" = look for one) is absolute or relative to the folder. Listed images whose files are
/// absent go to Recording::missing. Throws std::runtime_error naming the path on a missing folder
/// or a malformed file.
Recording load_euroc(const std::string& folder, const std::string& camera,
                     const std::string& truth_file, std::vector<std::string>& notes);

}  // namespace dfg::drone_source
