#include "hamming_matcher.hpp"

#include <cstddef>
#include <cstring>
#include <limits>

#include "ratio_test.hpp"

namespace dfg::matcher {
namespace {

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

}  // namespace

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

}  // namespace dfg::matcher
