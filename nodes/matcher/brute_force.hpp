#pragma once
// Brute-force descriptor matching with Lowe's ratio test and back-matching (thesis 4.2.1).
//
// A match (i, j) between descriptor sets A and B is kept when
//   - j is the nearest neighbour of a_i in B and d(a_i, b_j) < ratio * (distance to the second
//     nearest in B), and, with `mutual`,
//   - i is the nearest neighbour of b_j in A and passes the same ratio test in A.
// A row with fewer than two candidates on the other side has no ratio and is never matched.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dfg/msg/vision.hpp"

namespace dfg::matching {

struct MatchSettings {
  float ratio = 0.7f;
  bool mutual = true;
};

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

/// Hamming matching of binary descriptors (`bytes` per row), same rules.
class HammingMatcher {
 public:
  std::vector<msg::Match> match(const std::uint8_t* a, int na, const std::uint8_t* b, int nb,
                                int bytes, const MatchSettings& s);

 private:
  std::vector<std::int32_t> d_;  // na x nb distances (column-major)
  std::vector<std::int32_t> r1_, r2_, c1_, c2_;
  std::vector<int> ri1_, ri2_, ci1_, ci2_;
};

/// The same rules with cv::BFMatcher knnMatch (k = 2) in both directions: the reference and
/// the `backend: opencv` option. `binary` selects NORM_HAMMING, else NORM_L2.
std::vector<msg::Match> match_opencv(const void* a, int na, const void* b, int nb, int dim,
                                     bool binary, const MatchSettings& s);

/// Keeps the `max_matches` matches of smallest distance (all when max_matches <= 0 or fewer),
/// ordered by `first`.
void keep_best(std::vector<msg::Match>& m, int max_matches);

}  // namespace dfg::matching
