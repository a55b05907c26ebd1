#pragma once
// Adds a constant to every value: the smallest useful node, built out of tree.
#include <dfg/node.hpp>
#include <dfg_msg/scalar.hpp>
#include <offset_math.hpp>

class Offset final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.doc("Adds `offset` to every value");
    c.input<dfg::msg::Scalar>("in");
    c.output<dfg::msg::Scalar>("out");
    c.param<double>("offset", 1.0, "added to each value").range(-1e6, 1e6);
  }
  explicit Offset(const dfg::Params& p) : offset_(p.get<double>("offset")) {}
  void process(dfg::Context& ctx) override {
    auto in = ctx.input<dfg::msg::Scalar>("in");
    dfg::msg::Scalar out;
    out.stamp = in->stamp;
    out.value = offset_math::apply(in->value, offset_);
    ctx.publish("out", out);
  }

 private:
  double offset_;
};
