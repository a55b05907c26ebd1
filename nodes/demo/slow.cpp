#include "slow.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

namespace dfg::demo {

void Slow::declare(Contract& c) {
  c.doc("Forwards values after spending cost_ms on each; can throw on purpose (fail_every)");
  c.input<msg::Scalar>("in").default_queue(4, QueuePolicy::kDropOldest);
  c.output<msg::Scalar>("out");
  c.param<double>("cost_ms", 10.0, "real time spent per message").range(0, 60'000);
  c.param<std::string>("mode", "sleep", "how the time is spent").one_of({"sleep", "spin"});
  c.param<int>("fail_every", 0, "throw on every n-th message (0: never)").at_least(0);
}

Slow::Slow(const Params& p)
    : cost_ms_(p.get<double>("cost_ms")),
      spin_(p.get<std::string>("mode") == "spin"),
      fail_every_(p.get<std::int64_t>("fail_every")) {}

void Slow::process(Context& ctx) {
  auto in = ctx.input<msg::Scalar>("in");
  ++seen_;
  if (fail_every_ > 0 && seen_ % fail_every_ == 0)
    throw std::runtime_error("failing on purpose on message " + std::to_string(seen_));
  auto cost = std::chrono::duration<double, std::milli>(cost_ms_);
  if (spin_) {
    auto until = std::chrono::steady_clock::now() + cost;
    while (std::chrono::steady_clock::now() < until) {
    }
  } else if (cost_ms_ > 0) {
    std::this_thread::sleep_for(cost);
  }
  ctx.publish("out", in);
}

}  // namespace dfg::demo
