#pragma once
// Node types compiled into the framework tests (registered with Catalog::add), for what the
// demo plugin cannot show: another message type, large messages, ordering probes.
#include <vector>

#include "dfg/node.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::test {

struct Blob : Message {
  static constexpr std::string_view kTypeName = "dfg.test.Blob";
  std::vector<std::uint8_t> bytes;
};

/// Emits `count` blobs of `size` bytes at rate_hz.
class BlobSource final : public Node {
 public:
  static void declare(Contract& c) {
    c.source();
    c.output<Blob>("out");
    c.param<int>("count", 3, "blobs to emit").at_least(1);
    c.param<int>("size", 1 << 20, "bytes per blob").at_least(0);
    c.param<double>("rate_hz", 100.0, "rate").range(1e-3, 1e6);
  }
  explicit BlobSource(const Params& p)
      : count_(p.get<int>("count")), size_(p.get<int>("size")), rate_(p.get<double>("rate_hz")) {}
  void start(Context& ctx) override { ctx.every("tick", from_seconds(1.0 / rate_)); }
  void process(Context& ctx) override {
    Blob b;
    b.stamp = ctx.now();
    b.bytes.assign(static_cast<std::size_t>(size_), 0xab);
    ctx.publish("out", std::move(b));
    if (++sent_ >= count_) ctx.finish();
  }

 private:
  int count_, size_, sent_ = 0;
  double rate_;
};

/// Forwards each blob unchanged (the same object).
class BlobForward final : public Node {
 public:
  static void declare(Contract& c) {
    c.input<Blob>("in");
    c.output<Blob>("out");
  }
  explicit BlobForward(const Params&) {}
  void process(Context& ctx) override { ctx.publish("out", ctx.input<Blob>("in")); }
};

/// Records the order in which its inputs arrive: publishes each `x` value; counts `y` (the end
/// of a feedback loop) without publishing, so a cycle through it ends.
class OrderProbe final : public Node {
 public:
  static void declare(Contract& c) {
    c.input<msg::Scalar>("x").make_optional().default_queue(1000);
    c.input<msg::Scalar>("y").make_optional().default_queue(1000);
    c.output<msg::Scalar>("seen");
  }
  explicit OrderProbe(const Params&) {}
  void process(Context& ctx) override {
    if (ctx.trigger() == "y") {
      ctx.count("fed_back");
      return;
    }
    auto in = ctx.input<msg::Scalar>("x");
    msg::Scalar s;
    s.stamp = in->stamp;
    s.value = in->value;
    ctx.publish("seen", s);
  }
};

/// Sync::kLatest: `trigger` messages fire; `latest` gives the newest value seen (or -1).
class LatestJoin final : public Node {
 public:
  static void declare(Contract& c) {
    c.input<msg::Scalar>("trigger");
    c.input<msg::Scalar>("latest");
    c.output<msg::Scalar>("out");
    c.sync(Sync::kLatest, {"trigger", "latest"});
  }
  explicit LatestJoin(const Params&) {}
  void process(Context& ctx) override {
    auto l = ctx.input<msg::Scalar>("latest");
    msg::Scalar s;
    s.stamp = ctx.input<msg::Scalar>("trigger")->stamp;
    s.value = l ? l->value : -1;
    ctx.publish("out", s);
  }
};

inline void add_test_nodes(Catalog& c) {
  c.add(DFG_TYPE(LatestJoin, "latest_join"), "test");
  c.add(DFG_TYPE(BlobSource, "blob_source"), "test");
  c.add(DFG_TYPE(BlobForward, "blob_forward"), "test");
  c.add(DFG_TYPE(OrderProbe, "order_probe"), "test");
}

inline Catalog test_catalog() {
  Catalog c = Catalog::from_search_path();  // the demo plugin from the build tree
  add_test_nodes(c);
  return c;
}

}  // namespace dfg::test
