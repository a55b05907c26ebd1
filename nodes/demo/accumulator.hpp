#pragma once
#include "dfg/node.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::demo {

/// Sums the values it receives and serves the running total: a request carrying x is answered
/// with total + x.
class Accumulator final : public Node {
 public:
  static void declare(Contract& c);
  explicit Accumulator(const Params& p) : service_cost_ms_(p.get<double>("service_cost_ms")) {}
  void process(Context& ctx) override;
  msg::Scalar total(Context& ctx, const msg::Scalar& request);

 private:
  double sum_ = 0;
  Nanos last_stamp_ = 0;
  double service_cost_ms_;
};

}  // namespace dfg::demo
