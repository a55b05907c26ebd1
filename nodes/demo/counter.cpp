#include "counter.hpp"

namespace dfg::demo {

void Counter::declare(Contract& c) {
  c.doc("Source: emits count values start, start+step, ... at rate_hz, then finishes").source();
  c.output<msg::Scalar>("out", "the values, stamped with the time they were emitted");
  c.param<int>("count", 10, "how many values to emit (0: forever)").at_least(0);
  c.param<double>("rate_hz", 10.0, "emission rate").range(1e-3, 1e7);
  c.param<double>("start", 0.0, "first value");
  c.param<double>("step", 1.0, "increment");
}

Counter::Counter(const Params& p)
    : count_(p.get<std::int64_t>("count")),
      rate_hz_(p.get<double>("rate_hz")),
      next_value_(p.get<double>("start")),
      step_(p.get<double>("step")) {}

void Counter::start(Context& ctx) {
  ctx.every("tick", std::max<Nanos>(1, from_seconds(1.0 / rate_hz_)));
}

void Counter::process(Context& ctx) {
  msg::Scalar s;
  s.stamp = ctx.now();
  s.value = next_value_;
  ctx.publish("out", s);
  next_value_ += step_;
  if (count_ > 0 && ++emitted_ >= count_) ctx.finish();
}

}  // namespace dfg::demo
