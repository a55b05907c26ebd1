#pragma once
// The "matcher" node: correspondences between consecutive key images (thesis 4.2.1).
#include <memory>
#include <string>

#include "dfg/node.hpp"
#include "dfg_msg/vision.hpp"
#include "hamming_matcher.hpp"
#include "l2_matcher.hpp"
#include "match_settings.hpp"

namespace dfg::matcher {

/// Matches each key image's features against the previous key image's: Lowe ratio test with
/// back-matching, brute force (L2 for float descriptors, Hamming for binary ones).
class Matcher final : public Node {
 public:
  static void declare(Contract& c);
  explicit Matcher(const Params& p);
  void process(Context& ctx) override;

  /// The matches between two feature sets of the same descriptor kind (the node's core).
  std::vector<msg::Match> match(const msg::Features& first, const msg::Features& second);

 private:
  MatchSettings settings_;
  bool use_opencv_;
  int max_matches_;
  std::shared_ptr<const msg::Features> previous_;
  L2Matcher l2_;
  HammingMatcher hamming_;
};

}  // namespace dfg::matcher
