#pragma once
// Conversions of the types that others embed (KeyImage holds an Image and a Pose; Features a
// KeyImage; Matches two Features; RelativePose Poses and Matches). Each is defined in its
// type's codec file.
#include "codec_util.hpp"
#include "dfg_image.h"
#include "dfg_msg/image.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/vision.hpp"
#include "dfg_pose.h"
#include "dfg_vision.h"

namespace dfg::dds::codec {

void image_to_c(const msg::Image& m, dfg_msg_Image& c);
void image_from_c(const dfg_msg_Image& c, msg::Image& m);
void pose_to_c(const msg::Pose& m, dfg_msg_Pose& c);
void pose_from_c(const dfg_msg_Pose& c, msg::Pose& m);
void key_image_to_c(const msg::KeyImage& m, dfg_msg_KeyImage& c);
void key_image_from_c(const dfg_msg_KeyImage& c, msg::KeyImage& m);
void features_to_c(const msg::Features& m, dfg_msg_Features& c, Arena& arena);
void features_from_c(const dfg_msg_Features& c, msg::Features& m);
void matches_to_c(const msg::Matches& m, dfg_msg_Matches& c, Arena& arena);
void matches_from_c(const dfg_msg_Matches& c, msg::Matches& m);

}  // namespace dfg::dds::codec
