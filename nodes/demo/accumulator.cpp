#include "accumulator.hpp"

#include <chrono>
#include <thread>

namespace dfg::demo {

void Accumulator::declare(Contract& c) {
  c.doc("Sums its input; serves 'total' (request x -> reply sum + x)");
  c.input<msg::Scalar>("in");
  c.service<msg::Scalar, msg::Scalar>("total", &Accumulator::total,
                                      "running sum plus the request's value");
  c.param<double>("service_cost_ms", 0.0, "real time each request takes (to exercise timeouts)")
      .range(0, 60'000);
}

void Accumulator::process(Context& ctx) {
  auto in = ctx.input<msg::Scalar>("in");
  sum_ += in->value;
  last_stamp_ = in->stamp;
}

msg::Scalar Accumulator::total(Context&, const msg::Scalar& request) {
  if (service_cost_ms_ > 0)
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(service_cost_ms_));
  msg::Scalar reply;
  reply.stamp = request.stamp;
  reply.value = sum_ + request.value;
  return reply;
}

}  // namespace dfg::demo
