// Test-only nodes that fail on purpose (docs/reliability.md, "Node faults"): a relay that passes
// its input on unchanged until message `after`, then throws, segfaults or hangs. One type per
// message type the fault tests splice into the pipeline (poses and maps), so a fault can sit on
// any edge of it without changing a real node. Never on the default plugin path: the tests add
// their folder with DFG_PLUGIN_PATH.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "dfg/node.hpp"
#include "dfg/plugin.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"

namespace {

enum class Fault { kNone, kThrow, kSegfault, kHang };

Fault parse_fault(const std::string& s) {
  return s == "throw"      ? Fault::kThrow
         : s == "segfault" ? Fault::kSegfault
         : s == "hang"     ? Fault::kHang
                           : Fault::kNone;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

template <class T>
class FaultRelay final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.doc(
        "TEST ONLY: passes `in` to `out` unchanged; from message `after` + 1 on it throws, "
        "segfaults or hangs (`fault`)");
    c.input<T>("in", "any stream of this type");
    c.output<T>("out", "the same messages (none while faulting)");
    c.param<std::string>("fault", "none",
                         "none, throw, segfault (a write through a null pointer) or hang")
        .one_of({"none", "throw", "segfault", "hang"});
    c.param<int>("after", 0, "messages passed before the fault").range(0, 1 << 30);
    c.param<int>("count", 0,
                 "throw: messages that throw, then it passes again (0: every later one)")
        .range(0, 1 << 30);
    c.param<double>("hang_s", 5.0, "hang: how long the callback blocks (s, wall time)")
        .range(0.0, 3600.0);
    c.param<std::string>("once_file", "",
                         "segfault, hang: only when this file does not exist yet; it is created "
                         "first (a restarted process then runs normally)");
  }
  explicit FaultRelay(const dfg::Params& p)
      : fault_(parse_fault(p.get<std::string>("fault"))),
        after_(p.get<int>("after")),
        count_(p.get<int>("count")),
        hang_s_(p.get<double>("hang_s")),
        once_file_(p.get<std::string>("once_file")) {}

  void process(dfg::Context& ctx) override {
    auto in = ctx.input<T>("in");
    if (!in) return;
    ++seen_;
    if (seen_ > after_ && fault_ != Fault::kNone) {
      switch (fault_) {
        case Fault::kThrow:
          if (count_ == 0 || seen_ <= after_ + count_)
            throw std::runtime_error("fault injected on message " + std::to_string(seen_));
          break;
        case Fault::kSegfault:
          if (first_time()) segfault(ctx);
          break;
        case Fault::kHang:
          if (!hung_ && first_time()) {
            hung_ = true;
            ctx.log().warn("hanging in process(in) for {:.1f} s at {:.3f} s (message {})", hang_s_,
                           dfg::to_seconds(ctx.now()), seen_);
            std::this_thread::sleep_for(std::chrono::duration<double>(hang_s_));
            ctx.log().warn("hang over at {:.3f} s", dfg::to_seconds(ctx.now()));
          }
          break;
        case Fault::kNone:
          break;
      }
    }
    ctx.count("passed");
    ctx.publish("out", in);
  }

 private:
  bool first_time() {
    if (once_file_.empty()) return true;
    if (exists(once_file_)) return false;
    std::ofstream(once_file_) << "fault done\n";
    return true;
  }
  [[noreturn]] void segfault(dfg::Context& ctx) {
    ctx.log().error("segfaulting on purpose in process(in) at {:.3f} s (message {})",
                    dfg::to_seconds(ctx.now()), seen_);
    ctx.log().flush();
    std::fflush(nullptr);
    // A write through address 0 read from volatile memory: the compiler cannot know it is null,
    // so it can neither drop the store nor turn it into a trap (with `int* volatile p = nullptr`
    // g++ 12 -O2 removed the store and the process ended in the abort() below): a real SIGSEGV.
    volatile std::uintptr_t address = 0;
    *reinterpret_cast<volatile int*>(address) = 1;
    std::abort();  // not reached
  }

  Fault fault_;
  int after_, count_;
  double hang_s_;
  std::string once_file_;
  int seen_ = 0;
  bool hung_ = false;
};

}  // namespace

DFG_PLUGIN(DFG_TYPE(FaultRelay<dfg::msg::Pose>, "fault_relay_pose"),
           DFG_TYPE(FaultRelay<dfg::msg::OccupancyMap>, "fault_relay_map"))
