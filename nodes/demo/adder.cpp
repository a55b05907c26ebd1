#include "adder.hpp"

namespace dfg::demo {

void Adder::declare(Contract& c) {
  c.doc("Adds the values of a and b that carry the same stamp");
  c.input<msg::Scalar>("a");
  c.input<msg::Scalar>("b");
  c.output<msg::Scalar>("sum");
  c.sync(Sync::kExactStamp, {"a", "b"});
}

void Adder::process(Context& ctx) {
  auto a = ctx.input<msg::Scalar>("a");
  auto b = ctx.input<msg::Scalar>("b");
  msg::Scalar out;
  out.stamp = a->stamp;
  out.value = a->value + b->value;
  ctx.publish("sum", out);
}

}  // namespace dfg::demo
