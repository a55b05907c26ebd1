#include "opencv_match.hpp"

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "ratio_test.hpp"

namespace dfg::matcher {

std::vector<msg::Match> match_opencv(const void* a, int na, const void* b, int nb, int dim,
                                     bool binary, const MatchSettings& s) {
  if (na <= 0 || nb <= 0 || dim <= 0) return {};
  const int type = binary ? CV_8U : CV_32F;
  const cv::Mat A(na, dim, type, const_cast<void*>(a)), B(nb, dim, type, const_cast<void*>(b));
  cv::BFMatcher bf(binary ? cv::NORM_HAMMING : cv::NORM_L2);
  auto one_way = [&](const cv::Mat& q, const cv::Mat& t, std::vector<float>* d) {
    std::vector<std::vector<cv::DMatch>> knn;
    bf.knnMatch(q, t, knn, 2);
    std::vector<int> best(static_cast<std::size_t>(q.rows), -1);
    for (const auto& m : knn) {
      if (m.size() < 2 || !(m[0].distance < s.ratio * m[1].distance)) continue;
      best[static_cast<std::size_t>(m[0].queryIdx)] = m[0].trainIdx;
      if (d) (*d)[static_cast<std::size_t>(m[0].queryIdx)] = m[0].distance;
    }
    return best;
  };
  std::vector<float> fwd_d(static_cast<std::size_t>(na), 0.f);
  const auto fwd = one_way(A, B, &fwd_d);
  const auto bwd =
      s.mutual ? one_way(B, A, nullptr) : std::vector<int>(static_cast<std::size_t>(nb), -1);
  return combine(fwd, fwd_d, bwd, s.mutual);
}

}  // namespace dfg::matcher
