#pragma once
// What drone_source delegates to: the simulator or the dataset replay. Both run on timers of
// the node's Context (ctx.every / ctx.at), so they follow the deterministic clock and wall time.
#include "dfg/context.hpp"

namespace dfg::drone_source {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual void start(Context& ctx) = 0;
  virtual void process(Context& ctx) = 0;
};

}  // namespace dfg::drone_source
