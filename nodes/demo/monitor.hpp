#pragma once
#include "dfg/node.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::demo {

/// Calls the 'total' service periodically and publishes the replies; counts failed calls.
class Monitor final : public Node {
 public:
  static void declare(Contract& c);
  explicit Monitor(const Params& p);
  void start(Context& ctx) override;
  void process(Context& ctx) override;

 private:
  double rate_hz_, timeout_ms_;
  std::int64_t count_, calls_ = 0;
};

}  // namespace dfg::demo
