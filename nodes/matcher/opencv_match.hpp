#pragma once
#include <vector>

#include "dfg_msg/vision.hpp"
#include "match_settings.hpp"

namespace dfg::matcher {

/// The same rules with cv::BFMatcher knnMatch (k = 2) in both directions: the reference and
/// the `backend: opencv` option. `binary` selects NORM_HAMMING, else NORM_L2.
std::vector<msg::Match> match_opencv(const void* a, int na, const void* b, int nb, int dim,
                                     bool binary, const MatchSettings& s);

}  // namespace dfg::matcher
