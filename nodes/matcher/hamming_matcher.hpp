#pragma once
#include <cstdint>
#include <vector>

#include "dfg_msg/vision.hpp"
#include "match_settings.hpp"

namespace dfg::matcher {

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

}  // namespace dfg::matcher
