// Test nodes for the DDS tests: a source that emits one message of every type per tick (sample i
// as test/dds/messages.hpp makes it) and a sink that checks each message it gets against the
// same construction, writing "name received mismatched" lines to a report file at stop().
#include <spdlog/logger.h>

#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "../messages.hpp"
#include "dfg/node.hpp"
#include "dfg/plugin.hpp"

namespace dfg::testmsg {

namespace {

struct Declare {
  Contract& c;
  bool outputs;
  template <class T, class Make>
  void operator()(const char* name, Make) {
    if (outputs)
      c.output<T>(name);
    else
      c.input<T>(name).default_queue(1024).make_optional();
  }
};

}  // namespace

class AllTypesSource final : public Node {
 public:
  static void declare(Contract& c) {
    c.doc("Test source: one message of every type per tick (test/dds/messages.hpp)").source();
    for_each_type(Declare{c, true});
    c.param<int>("count", 10, "ticks").at_least(1);
    c.param<double>("rate_hz", 20.0, "tick rate").range(0.1, 1000);
    c.param<bool>("large", false, "every third sample with large sequences");
  }
  explicit AllTypesSource(const Params& p)
      : count_(p.get<std::int64_t>("count")),
        rate_(p.get<double>("rate_hz")),
        large_(p.get<bool>("large")) {}
  void start(Context& ctx) override { ctx.every("tick", from_seconds(1.0 / rate_)); }
  void process(Context& ctx) override {
    std::uint64_t i = static_cast<std::uint64_t>(++emitted_);
    for_each_type(Emit{ctx, i, large_});
    if (emitted_ >= count_) ctx.finish();
  }

 private:
  struct Emit {
    Context& ctx;
    std::uint64_t i;
    bool big;
    template <class T, class Make>
    void operator()(const char* name, Make make) {
      ctx.publish(name, make(i, big));
    }
  };
  std::int64_t count_, emitted_ = 0;
  double rate_;
  bool large_;
};

class AllTypesSink final : public Node {
 public:
  static void declare(Contract& c) {
    c.doc(
        "Test sink: checks every message against test/dds/messages.hpp; writes a report at stop()");
    for_each_type(Declare{c, false});
    c.param<bool>("large", false, "as the source's");
    c.param<std::string>("report", "", "file for 'name received mismatched' lines");
  }
  explicit AllTypesSink(const Params& p)
      : large_(p.get<bool>("large")), report_(p.get<std::string>("report")) {
    for_each_type(Register{*this});
  }
  void process(Context& ctx) override {
    std::string port(ctx.trigger());
    auto it = check_.find(port);
    if (it == check_.end()) return;
    std::string d = it->second(ctx);
    ++received_[port];
    if (!d.empty()) {
      ++mismatched_[port];
      ctx.count("mismatch_" + port);
      ctx.log().warn("{}: {}", port, d);
    }
  }
  void stop(Context& ctx) override {
    if (report_.empty()) return;
    std::FILE* f = std::fopen(report_.c_str(), "w");
    if (!f) {
      ctx.log().error("cannot write {}", report_);
      return;
    }
    for (const auto& [name, _] : check_)
      std::fprintf(f, "%s %lld %lld\n", name.c_str(), static_cast<long long>(received_[name]),
                   static_cast<long long>(mismatched_[name]));
    std::fclose(f);
  }

 private:
  struct Register {
    AllTypesSink& self;
    template <class T, class Make>
    void operator()(const char* name, Make make) {
      std::string port = name;
      bool big = self.large_;
      self.check_[port] = [port, make, big](Context& ctx) {
        auto m = ctx.input<T>(port);
        return diff(*m, make(m->seq, big));
      };
    }
  };
  bool large_;
  std::string report_;
  std::map<std::string, std::function<std::string(Context&)>> check_;
  std::map<std::string, std::int64_t> received_, mismatched_;
};

}  // namespace dfg::testmsg

DFG_PLUGIN(DFG_TYPE(dfg::testmsg::AllTypesSource, "all_types_source"),
           DFG_TYPE(dfg::testmsg::AllTypesSink, "all_types_sink"))
