#include "scale.hpp"

namespace dfg::demo {

void Scale::declare(Contract& c) {
  c.doc("Multiplies every value by a factor (a doubler by default)");
  c.input<msg::Scalar>("in");
  c.output<msg::Scalar>("out", "in * factor, same stamp");
  c.param<double>("factor", 2.0, "multiplier").range(-1e9, 1e9);
}

void Scale::process(Context& ctx) {
  auto in = ctx.input<msg::Scalar>("in");
  msg::Scalar out;
  out.stamp = in->stamp;  // the time of the measurement, not of processing
  out.value = in->value * factor_;
  ctx.publish("out", out);
}

}  // namespace dfg::demo
