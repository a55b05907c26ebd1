#pragma once
#include <Eigen/Core>
#include <vector>

#include "dfg_msg/vision.hpp"
#include "match_settings.hpp"

namespace dfg::matcher {

/// L2 matching of float descriptors (row-major, `dim` floats per row). All distances of both
/// directions come from one matrix product: ||a||^2 + ||b||^2 - 2 A B^T (Eigen GEMM); the two
/// nearest candidates of each row and column are then re-measured exactly, so the ratio test
/// decides like a direct L2 matcher (cv::BFMatcher) does. Keeps its buffers between calls.
class L2Matcher {
 public:
  std::vector<msg::Match> match(const float* a, int na, const float* b, int nb, int dim,
                                const MatchSettings& s);

 private:
  std::vector<float> d_;  // na x nb squared distances (column-major); grows, never shrinks
  Eigen::VectorXf na2_, nb2_;
  std::vector<float> r1_, r2_, c1_, c2_;
  std::vector<int> ri1_, ri2_, ci1_, ci2_;
};

}  // namespace dfg::matcher
