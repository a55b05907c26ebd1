#pragma once
#include "dfg/node.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::demo {

/// Forwards values after spending `cost_ms` of real time on each (sleeping or spinning), and
/// can be told to fail: throws on every n-th message (`fail_every`) to exercise error policies.
class Slow final : public Node {
 public:
  static void declare(Contract& c);
  explicit Slow(const Params& p);
  void process(Context& ctx) override;

 private:
  double cost_ms_;
  bool spin_;
  std::int64_t fail_every_, seen_ = 0;
};

}  // namespace dfg::demo
