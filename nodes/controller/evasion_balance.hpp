#pragma once
// EvasionBalance: keeps evasion to both sides balanced (thesis 5.2.1): counts how often the
// drone evaded to either side and says which side to try first (the less frequent one).
#include <array>

namespace dfg::controller {

enum class Side { kLeft = 0, kRight = 1 };

/// +1 for left (alpha > 0, +y in Q), -1 for right.
inline double sign_of(Side s) { return s == Side::kLeft ? 1.0 : -1.0; }
inline const char* name_of(Side s) { return s == Side::kLeft ? "left" : "right"; }
inline Side other(Side s) { return s == Side::kLeft ? Side::kRight : Side::kLeft; }

class EvasionBalance {
 public:
  /// `on_tie`: the side tried first while both counts are equal.
  explicit EvasionBalance(Side on_tie) : tie_(on_tie) {}

  /// The order to try the sides in: the less evaded first.
  std::array<Side, 2> order() const {
    Side first = tie_;
    if (count(Side::kLeft) < count(Side::kRight)) first = Side::kLeft;
    if (count(Side::kRight) < count(Side::kLeft)) first = Side::kRight;
    return {first, other(first)};
  }
  void evaded(Side s) { ++counts_[static_cast<int>(s)]; }
  int count(Side s) const { return counts_[static_cast<int>(s)]; }

 private:
  Side tie_;
  std::array<int, 2> counts_{0, 0};
};

}  // namespace dfg::controller
