#pragma once
// The scans and decisions that L2Matcher, HammingMatcher and match_opencv share: the two nearest
// candidates of many rows and of one column, the ratio test on them, and back-matching. Inline
// (and compiled with -O3 where used, see CMakeLists.txt) so that the scans vectorize.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "dfg_msg/vision.hpp"

namespace dfg::matcher {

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
inline void reset(std::vector<T>& v, std::size_t n, T value) {
  v.assign(n, value);
}

// Ratio test + back-matching from the refined nearest/second-nearest of both directions.
// fwd_j[i]: nearest j of row i (-1: rejected by its ratio test), bwd_i[j] likewise.
inline std::vector<msg::Match> combine(const std::vector<int>& fwd_j,
                                       const std::vector<float>& fwd_d,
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

// Refines the two candidates (c1, c2) of one row or column with exact distances and applies
// the ratio test: returns the nearest index, or -1.
template <class Dist>
inline int decide(int c1, int c2, float ratio, Dist dist, float& d_out) {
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

}  // namespace dfg::matcher
