#pragma once
// The rules of brute-force descriptor matching with Lowe's ratio test and back-matching
// (thesis 4.2.1).
//
// A match (i, j) between descriptor sets A and B is kept when
//   - j is the nearest neighbour of a_i in B and d(a_i, b_j) < ratio * (distance to the second
//     nearest in B), and, with `mutual`,
//   - i is the nearest neighbour of b_j in A and passes the same ratio test in A.
// A row with fewer than two candidates on the other side has no ratio and is never matched.

namespace dfg::matcher {

struct MatchSettings {
  float ratio = 0.7f;
  bool mutual = true;
};

}  // namespace dfg::matcher
