#pragma once
#include "dfg/node.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::demo {

/// Adds the values of `a` and `b` that carry the same stamp (exact-stamp synchronization).
class Adder final : public Node {
 public:
  static void declare(Contract& c);
  explicit Adder(const Params&) {}
  void process(Context& ctx) override;
};

}  // namespace dfg::demo
