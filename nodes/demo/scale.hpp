#pragma once
#include "dfg/node.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::demo {

/// Multiplies every value by `factor` (the "doubler" with its default).
class Scale final : public Node {
 public:
  static void declare(Contract& c);
  explicit Scale(const Params& p) : factor_(p.get<double>("factor")) {}
  void process(Context& ctx) override;

 private:
  double factor_;
};

}  // namespace dfg::demo
