#pragma once
// Callback-duration histogram: log-linear buckets (32 per power of two, ~3% resolution), fixed
// memory however long a run lasts (a 30-minute soak must not grow it).
#include <array>
#include <cstdint>

#include "dfg/time.hpp"

namespace dfg::detail {

class Histogram {
 public:
  void add(Nanos v) {
    if (v < 0) v = 0;
    ++buckets_[index(static_cast<std::uint64_t>(v))];
    ++count_;
    total_ += v;
    if (v > max_) max_ = v;
  }
  std::int64_t count() const { return count_; }
  Nanos total() const { return total_; }
  Nanos max() const { return max_; }
  /// The q-quantile (0..1), as the lower edge of its bucket (exact below 32 ns).
  Nanos quantile(double q) const {
    if (count_ == 0) return 0;
    std::int64_t rank = static_cast<std::int64_t>(q * static_cast<double>(count_ - 1));
    std::int64_t seen = 0;
    for (std::size_t i = 0; i < buckets_.size(); ++i) {
      seen += buckets_[i];
      if (seen > rank) return lower_edge(i);
    }
    return max_;
  }

 private:
  static constexpr std::size_t kSub = 32;
  static std::size_t index(std::uint64_t v) {
    if (v < kSub) return v;
    int e = 63 - __builtin_clzll(v);  // >= 5
    std::uint64_t mant = (v >> (e - 5)) & (kSub - 1);
    return static_cast<std::size_t>(kSub) * static_cast<std::size_t>(e - 4) + mant;
  }
  static Nanos lower_edge(std::size_t i) {
    if (i < kSub) return static_cast<Nanos>(i);
    int e = static_cast<int>(i / kSub) + 4;
    std::uint64_t mant = i % kSub;
    return static_cast<Nanos>((kSub + mant) << (e - 5));
  }
  std::array<std::int64_t, kSub * 60> buckets_{};  // 60 powers of two: up to ~36 years
  std::int64_t count_ = 0;
  Nanos total_ = 0, max_ = 0;
};

}  // namespace dfg::detail
