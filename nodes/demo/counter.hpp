#pragma once
#include "dfg/node.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::demo {

/// A source: emits start, start+step, ... at rate_hz, `count` values, then finishes.
class Counter final : public Node {
 public:
  static void declare(Contract& c);
  explicit Counter(const Params& p);
  void start(Context& ctx) override;
  void process(Context& ctx) override;

 private:
  std::int64_t count_, emitted_ = 0;
  double rate_hz_, next_value_, step_;
};

}  // namespace dfg::demo
