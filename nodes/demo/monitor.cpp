#include "monitor.hpp"

#include <spdlog/logger.h>

namespace dfg::demo {

void Monitor::declare(Contract& c) {
  c.doc("Calls a Scalar->Scalar service at rate_hz and publishes each reply");
  c.client<msg::Scalar, msg::Scalar>("total", "the service to call");
  c.output<msg::Scalar>("reply");
  c.param<double>("rate_hz", 2.0, "call rate").range(1e-3, 1e6);
  c.param<double>("timeout_ms", 100.0, "call timeout").range(0, 3.6e6);
  c.param<int>("count", 0, "stop calling after this many calls (0: never stop)").at_least(0);
  c.counter("call_timeout", "calls that got no reply in timeout_ms");
  c.counter("call_unavailable", "calls that found no server");
  c.counter("call_server error", "calls whose server threw");
}

Monitor::Monitor(const Params& p)
    : rate_hz_(p.get<double>("rate_hz")),
      timeout_ms_(p.get<double>("timeout_ms")),
      count_(p.get<std::int64_t>("count")) {}

void Monitor::start(Context& ctx) { ctx.every("poll", from_seconds(1.0 / rate_hz_)); }

void Monitor::process(Context& ctx) {
  msg::Scalar req;
  req.stamp = ctx.now();
  auto r = ctx.call<msg::Scalar>("total", req, from_millis(timeout_ms_));
  if (r) {
    ctx.publish("reply", r.reply);
  } else {
    ctx.count(std::string("call_") + to_string(r.status));
    ctx.log().warn("call failed: {} ({})", to_string(r.status), r.error);
  }
  if (count_ > 0 && ++calls_ >= count_) ctx.cancel("poll");
}

}  // namespace dfg::demo
