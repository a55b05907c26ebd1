#include "l2_matcher.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

#include "ratio_test.hpp"

namespace dfg::matcher {
namespace {

double l2(const float* a, const float* b, int dim) {
  double s = 0;
  for (int k = 0; k < dim; ++k) {
    const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
    s += d * d;
  }
  return std::sqrt(s);
}

}  // namespace

std::vector<msg::Match> L2Matcher::match(const float* a, int na, const float* b, int nb, int dim,
                                         const MatchSettings& s) {
  if (na <= 0 || nb <= 0 || dim <= 0) return {};
  using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMat> A(a, na, dim), B(b, nb, dim);
  na2_ = A.rowwise().squaredNorm();
  nb2_ = B.rowwise().squaredNorm();
  d_.resize(static_cast<std::size_t>(na) * static_cast<std::size_t>(nb));  // keeps its capacity
  Eigen::Map<Eigen::MatrixXf> D(d_.data(), na, nb);
  D.noalias() = A * B.transpose();  // one GEMM serves both directions

  constexpr float kMax = std::numeric_limits<float>::max();
  const auto nau = static_cast<std::size_t>(na), nbu = static_cast<std::size_t>(nb);
  reset(r1_, nau, kMax);
  reset(r2_, nau, kMax);
  reset(ri1_, nau, -1);
  reset(ri2_, nau, -1);
  c1_.resize(nbu);
  c2_.resize(nbu);
  ci1_.resize(nbu);
  ci2_.resize(nbu);
  // Squared distance d(i, j) = na2[i] + nb2[j] - 2 G(i, j): row i orders its candidates by
  // nb2[j] - 2G, column j by na2[i] - 2G; the constant is added back afterwards. G is read
  // twice per column while it is in L1 and never rewritten.
  const float* na2 = na2_.data();
  for (int j = 0; j < nb; ++j) {
    const float* g = d_.data() + static_cast<std::ptrdiff_t>(j) * na;
    const float bj = nb2_[j];
    update_rows<float>([&](int i) { return bj - 2.0f * g[i]; }, na, j, r1_.data(), r2_.data(),
                       ri1_.data(), ri2_.data());
    const auto ju = static_cast<std::size_t>(j);
    column_top2<float>([&](int i) { return na2[i] - 2.0f * g[i]; }, na, c1_[ju], c2_[ju], ci1_[ju],
                       ci2_[ju]);
  }

  // Ratio test on the GEMM distances; a decision within the GEMM's rounding of the threshold
  // is taken again on exact distances, so the result is that of a direct L2 matcher.
  const float max_b2 = nb2_.size() ? nb2_.maxCoeff() : 0.f,
              max_a2 = na2_.size() ? na2_.maxCoeff() : 0.f;
  const double r2 = static_cast<double>(s.ratio) * s.ratio;
  auto decide_gemm = [&](int c1, int c2, double d1, double d2, double scale, auto exact) {
    if (c1 < 0 || c2 < 0) return -1;
    const double margin = 1e-5 * scale;
    if (d1 < r2 * d2 - margin) return c1;
    if (d1 > r2 * d2 + margin) return -1;
    float unused = 0;
    return decide(c1, c2, s.ratio, exact, unused);
  };
  std::vector<int> fwd(nau, -1), bwd(nbu, -1);
  for (int i = 0; i < na; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const float* ai = a + iu * static_cast<std::size_t>(dim);
    fwd[iu] = decide_gemm(
        ri1_[iu], ri2_[iu], r1_[iu] + na2[i], r2_[iu] + na2[i], na2[i] + max_b2, [&](int j) {
          return l2(ai, b + static_cast<std::size_t>(j) * static_cast<std::size_t>(dim), dim);
        });
  }
  if (s.mutual) {
    for (int j = 0; j < nb; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const float* bj = b + ju * static_cast<std::size_t>(dim);
      bwd[ju] = decide_gemm(
          ci1_[ju], ci2_[ju], c1_[ju] + nb2_[j], c2_[ju] + nb2_[j], nb2_[j] + max_a2, [&](int i) {
            return l2(bj, a + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim), dim);
          });
    }
  }
  std::vector<float> no_d(nau, 0.f);
  std::vector<msg::Match> out = combine(fwd, no_d, bwd, s.mutual);
  for (auto& m : out)  // the exact distance of every kept match
    m.distance = static_cast<float>(
        l2(a + static_cast<std::size_t>(m.first) * static_cast<std::size_t>(dim),
           b + static_cast<std::size_t>(m.second) * static_cast<std::size_t>(dim), dim));
  return out;
}

}  // namespace dfg::matcher
