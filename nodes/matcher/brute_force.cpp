#include "brute_force.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

namespace dfg::matching {
namespace {

// The running two smallest values (and their indices) of many rows at once, for column j:
// element-wise over i, so the compiler vectorizes it. value(i) is row i's value in column j
// (anything that orders row i's candidates like their distances do).
template <class T, class Value>
inline void update_rows(Value value, int n, int j, T* r1, T* r2, int* ri1, int* ri2) {
  for (int i = 0; i < n; ++i) {
    const T v = value(i);
    const bool lt1 = v < r1[i], lt2 = v < r2[i];
    r2[i] = lt1 ? r1[i] : (lt2 ? v : r2[i]);
    ri2[i] = lt1 ? ri1[i] : (lt2 ? j : ri2[i]);
    r1[i] = lt1 ? v : r1[i];
    ri1[i] = lt1 ? j : ri1[i];
  }
}

// The two smallest values of one column (value(i) for row i): kept per lane, so it vectorizes
// like update_rows, then the lanes' winners merged.
template <class T, class Value>
inline void column_top2(Value value, int n, T& m1, T& m2, int& i1, int& i2) {
  constexpr int L = 16;
  constexpr T kMax = std::numeric_limits<T>::max();
  T l1[L], l2[L];
  int li1[L], li2[L];
  for (int l = 0; l < L; ++l) {
    l1[l] = l2[l] = kMax;
    li1[l] = li2[l] = -1;
  }
  int i0 = 0;
  for (; i0 + L <= n; i0 += L) {
    for (int l = 0; l < L; ++l) {
      const T v = value(i0 + l);
      const bool lt1 = v < l1[l], lt2 = v < l2[l];
      l2[l] = lt1 ? l1[l] : (lt2 ? v : l2[l]);
      li2[l] = lt1 ? li1[l] : (lt2 ? i0 + l : li2[l]);
      l1[l] = lt1 ? v : l1[l];
      li1[l] = lt1 ? i0 + l : li1[l];
    }
  }
  m1 = m2 = kMax;
  i1 = i2 = -1;
  auto offer = [&](T v, int i) {
    if (i < 0) return;
    if (v < m1 || (v == m1 && i < i1)) {
      m2 = m1;
      i2 = i1;
      m1 = v;
      i1 = i;
    } else if (v < m2 || (v == m2 && i < i2)) {
      m2 = v;
      i2 = i;
    }
  };
  for (int l = 0; l < L; ++l) {
    offer(l1[l], li1[l]);
    offer(l2[l], li2[l]);
  }
  for (int i = i0; i < n; ++i) offer(value(i), i);
}

template <class T>
void reset(std::vector<T>& v, std::size_t n, T value) {
  v.assign(n, value);
}

// Ratio test + back-matching from the refined nearest/second-nearest of both directions.
// fwd_j[i]: nearest j of row i (-1: rejected by its ratio test), bwd_i[j] likewise.
std::vector<msg::Match> combine(const std::vector<int>& fwd_j, const std::vector<float>& fwd_d,
                                const std::vector<int>& bwd_i, bool mutual) {
  std::vector<msg::Match> out;
  for (std::size_t i = 0; i < fwd_j.size(); ++i) {
    const int j = fwd_j[i];
    if (j < 0) continue;
    if (mutual && bwd_i[static_cast<std::size_t>(j)] != static_cast<int>(i)) continue;
    out.push_back(msg::Match{static_cast<std::int32_t>(i), j, fwd_d[i]});
  }
  return out;
}

double l2(const float* a, const float* b, int dim) {
  double s = 0;
  for (int k = 0; k < dim; ++k) {
    const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
    s += d * d;
  }
  return std::sqrt(s);
}

int hamming(const std::uint8_t* a, const std::uint8_t* b, int bytes) {
  int s = 0, k = 0;
  for (; k + 8 <= bytes; k += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a + k, 8);
    std::memcpy(&y, b + k, 8);
    s += __builtin_popcountll(x ^ y);
  }
  for (; k < bytes; ++k) s += __builtin_popcount(static_cast<unsigned>(a[k] ^ b[k]));
  return s;
}

// Refines the two candidates (c1, c2) of one row or column with exact distances and applies
// the ratio test: returns the nearest index, or -1.
template <class Dist>
int decide(int c1, int c2, float ratio, Dist dist, float& d_out) {
  if (c1 < 0 || c2 < 0) return -1;
  double d1 = dist(c1), d2 = dist(c2);
  if (d2 < d1) {
    std::swap(d1, d2);
    std::swap(c1, c2);
  }
  if (!(d1 < static_cast<double>(ratio) * d2)) return -1;
  d_out = static_cast<float>(d1);
  return c1;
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

std::vector<msg::Match> HammingMatcher::match(const std::uint8_t* a, int na, const std::uint8_t* b,
                                              int nb, int bytes, const MatchSettings& s) {
  if (na <= 0 || nb <= 0 || bytes <= 0) return {};
  constexpr std::int32_t kMax = std::numeric_limits<std::int32_t>::max();
  const auto nau = static_cast<std::size_t>(na), nbu = static_cast<std::size_t>(nb),
             bu = static_cast<std::size_t>(bytes);
  reset(r1_, nau, kMax);
  reset(r2_, nau, kMax);
  reset(ri1_, nau, -1);
  reset(ri2_, nau, -1);
  c1_.resize(nbu);
  c2_.resize(nbu);
  ci1_.resize(nbu);
  ci2_.resize(nbu);
  d_.resize(nau);  // one column at a time
  for (int j = 0; j < nb; ++j) {
    const std::uint8_t* bj = b + static_cast<std::size_t>(j) * bu;
    for (std::size_t i = 0; i < nau; ++i) d_[i] = hamming(a + i * bu, bj, bytes);
    const std::int32_t* d = d_.data();
    update_rows<std::int32_t>([&](int i) { return d[i]; }, na, j, r1_.data(), r2_.data(),
                              ri1_.data(), ri2_.data());
    const auto ju = static_cast<std::size_t>(j);
    column_top2<std::int32_t>([&](int i) { return d[i]; }, na, c1_[ju], c2_[ju], ci1_[ju],
                              ci2_[ju]);
  }
  std::vector<int> fwd(nau, -1), bwd(nbu, -1);
  std::vector<float> fwd_d(nau, 0.f);
  float unused = 0;
  for (std::size_t i = 0; i < nau; ++i)
    fwd[i] = decide(
        ri1_[i], ri2_[i], s.ratio,
        [&](int j) {
          return static_cast<double>(
              hamming(a + i * bu, b + static_cast<std::size_t>(j) * bu, bytes));
        },
        fwd_d[i]);
  if (s.mutual)
    for (std::size_t j = 0; j < nbu; ++j)
      bwd[j] = decide(
          ci1_[j], ci2_[j], s.ratio,
          [&](int i) {
            return static_cast<double>(
                hamming(b + j * bu, a + static_cast<std::size_t>(i) * bu, bytes));
          },
          unused);
  return combine(fwd, fwd_d, bwd, s.mutual);
}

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

void keep_best(std::vector<msg::Match>& m, int max_matches) {
  if (max_matches <= 0 || static_cast<int>(m.size()) <= max_matches) return;
  std::nth_element(
      m.begin(), m.begin() + max_matches, m.end(),
      [](const msg::Match& x, const msg::Match& y) { return x.distance < y.distance; });
  m.resize(static_cast<std::size_t>(max_matches));
  std::sort(m.begin(), m.end(),
            [](const msg::Match& x, const msg::Match& y) { return x.first < y.first; });
}

}  // namespace dfg::matching
