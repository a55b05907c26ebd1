#pragma once
// Node: the unit of computation in a dfg graph.
//
//   class Doubler final : public dfg::Node {
//    public:
//     static void declare(dfg::Contract& c) {
//       c.doc("Multiplies every value by a factor");
//       c.input<dfg::msg::Scalar>("in");
//       c.output<dfg::msg::Scalar>("out");
//       c.param<double>("factor", 2.0, "multiplier").range(-1e6, 1e6);
//     }
//     explicit Doubler(const dfg::Params& p) : factor_(p.get<double>("factor")) {}
//     void process(dfg::Context& ctx) override {
//       auto in = ctx.input<dfg::msg::Scalar>("in");
//       dfg::msg::Scalar out;
//       out.stamp = in->stamp;
//       out.value = in->value * factor_;
//       ctx.publish("out", out);
//     }
//    private:
//     double factor_;
//   };
//   DFG_NODE(Doubler, "doubler")
//
// The executor guarantees that the callbacks of one node instance (start, process, service
// handlers, stop) never run concurrently, so a node needs no locks for its own state.
#include "dfg/context.hpp"
#include "dfg/contract.hpp"
#include "dfg/message.hpp"
#include "dfg/value.hpp"

namespace dfg {

class Node {
 public:
  virtual ~Node() = default;
  Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  /// Once, before any message or timer: set timers here.
  virtual void start(Context& /*ctx*/) {}
  /// For every input trigger (as grouped by the contract's sync policies) and every timer.
  virtual void process(Context& ctx) = 0;
  /// Once, after the last callback (flush files, save maps).
  virtual void stop(Context& /*ctx*/) {}
};

}  // namespace dfg

#include "dfg/plugin.hpp"
