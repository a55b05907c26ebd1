// GraphView on a running executor: what a sink gets from the taps, synchronous (a recording:
// every message, in order) and asynchronous (the live view: only watched channels, converted on
// the view's thread, a pose's path kept while unwatched). Run under ThreadSanitizer in CI.
#include "dfg_view/graph_view.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/node.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::view {
namespace {

/// Publishes `count` heights and poses at 100 Hz (the pose moving 0.1 m per message).
class Flyer final : public Node {
 public:
  static void declare(Contract& c) {
    c.source();
    c.output<msg::Scalar>("height");
    c.output<msg::Pose>("pose");
    c.output<msg::Scalar>("unwatched");
    c.param<int>("count", 50, "messages per output").at_least(1);
  }
  explicit Flyer(const Params& p) : count_(p.get<int>("count")) {}
  void start(Context& ctx) override { ctx.every("tick", 10'000'000); }
  void process(Context& ctx) override {
    msg::Scalar h;
    h.stamp = ctx.now();
    h.value = sent_;
    ctx.publish("height", h);
    ctx.publish("unwatched", h);
    msg::Pose p;
    p.stamp = ctx.now();
    p.T.t.z = 0.1 * sent_;
    ctx.publish("pose", std::move(p));
    if (++sent_ >= count_) ctx.finish();
  }

 private:
  int count_, sent_ = 0;
};

class FakeSink final : public ViewSink {
 public:
  std::uint32_t add_channel(const ChannelSpec& c) override {
    topics.push_back(c.topic);
    return static_cast<std::uint32_t>(topics.size() - 1);
  }
  bool wants(std::uint32_t ch) const override { return watched.count(topics[ch]) > 0; }
  void write(std::uint32_t ch, Nanos stamp, Nanos, std::vector<std::uint8_t>) override {
    std::lock_guard<std::mutex> lock(mu);
    got.emplace_back(topics[ch], stamp);
  }
  std::vector<std::string> topics;
  std::set<std::string> watched;
  std::mutex mu;
  std::vector<std::pair<std::string, Nanos>> got;
  std::size_t count(const std::string& topic) {
    std::lock_guard<std::mutex> lock(mu);
    std::size_t n = 0;
    for (const auto& g : got) n += g.first == topic;
    return n;
  }
};

const Catalog& catalog() {
  static const Catalog c = [] {
    Catalog cat = Catalog::on_demand({});
    cat.add(DFG_TYPE(Flyer, "flyer"), "test");
    return cat;
  }();
  return c;
}

GraphSpec flight(std::vector<std::string> set = {}) {
  return load_graph_text("graph: t\nclock: deterministic\nnodes:\n  fly:\n    type: flyer\n",
                         "t.yaml", catalog(), {std::move(set)});
}

TEST(GraphView, ARecordingGetsEveryMessageInOrder) {
  FakeSink sink;
  sink.watched = {"/fly/height", "/fly/pose", "/tf", "/fly/pose/path", "/fly/unwatched"};
  GraphViewOptions o;
  o.asynchronous = false;
  o.metrics_period = 0;
  GraphSpec g = flight();
  GraphView view(g, catalog(), sink, o);
  EXPECT_EQ(view.channels(), 5u);  // height, unwatched, pose, /tf, path
  Executor ex(g, catalog());
  view.attach(ex);
  ASSERT_TRUE(ex.run().ok);
  view.close();
  EXPECT_EQ(sink.count("/fly/height"), 50u);
  EXPECT_EQ(sink.count("/tf"), 50u);
  Nanos last = -1;
  for (const auto& [topic, stamp] : sink.got)
    if (topic == "/fly/height") {
      EXPECT_GT(stamp, last);
      last = stamp;
    }
  EXPECT_EQ(view.stats().converted, 150u);
  EXPECT_EQ(view.stats().failed, 0u);
}

TEST(GraphView, TheLiveViewConvertsOnlyWhatIsWatched) {
  FakeSink sink;
  sink.watched = {"/fly/height", "/fly/pose/path"};
  GraphViewOptions o;
  o.queue = 1000;  // nothing dropped: the count below is exact
  o.view.path_period = 0;
  o.view.path_step = 0.25;
  GraphSpec g = flight();
  GraphView view(g, catalog(), sink, o);
  Executor ex(g, catalog());
  view.attach(ex);
  ASSERT_TRUE(ex.run().ok);
  // The view's thread drains what the run handed over.
  for (int k = 0; k < 500 && view.stats().converted < 100; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  view.close();
  EXPECT_EQ(sink.count("/fly/height"), 50u);
  EXPECT_EQ(sink.count("/fly/unwatched"), 0u);
  EXPECT_EQ(sink.count("/fly/pose"), 0u);
  EXPECT_EQ(sink.count("/tf"), 0u);
  EXPECT_EQ(sink.count("/fly/pose/path"), 50u);
  // heights + every pose (kept for the path); never the unwatched output
  EXPECT_EQ(view.stats().converted, 100u);
  EXPECT_EQ(view.stats().dropped, 0u);
}

TEST(GraphView, AFullQueueDropsTheOldestAndCounts) {
  FakeSink sink;
  sink.watched = {"/fly/height"};
  GraphViewOptions o;
  o.queue = 1;
  o.metrics_period = 0;
  GraphSpec g = flight({"fly.count=2000"});
  GraphView view(g, catalog(), sink, o);
  Executor ex(g, catalog());
  view.attach(ex);
  ASSERT_TRUE(ex.run().ok);
  for (int k = 0; k < 500; ++k) {
    const auto s = view.stats();
    if (s.converted + s.dropped >= 4000) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  view.close();
  const auto s = view.stats();
  // every height and pose handed over was either converted or counted as dropped
  EXPECT_EQ(s.converted + s.dropped, 4000u);
}

TEST(GraphView, AGraphWithNothingToShowIsAnError) {
  FakeSink sink;
  Catalog cat = Catalog::on_demand({});
  EXPECT_THROW(GraphView(GraphSpec{}, cat, sink, {}), std::runtime_error);
}

}  // namespace
}  // namespace dfg::view
