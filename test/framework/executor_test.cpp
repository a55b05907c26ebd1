// The executor on whole graphs: zero copy, ordering, strands, queue policies, determinism,
// services, error policies, shutdown, tracing.
#include <gtest/gtest.h>

#include <spdlog/sinks/ostream_sink.h>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/testing.hpp"
#include "test_nodes.hpp"

namespace {

// Two instances meet here: each waits (up to 5 s) until the other is inside process() too.
// Only possible when different nodes run in parallel. Test-only shared state.
std::atomic<int> g_rendezvous{0};
std::atomic<int> g_met{0};

class Rendezvous final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.source();
    c.output<dfg::msg::Scalar>("out");
  }
  explicit Rendezvous(const dfg::Params&) {}
  void start(dfg::Context& ctx) override { ctx.at("go", ctx.now()); }
  void process(dfg::Context& ctx) override {
    g_rendezvous.fetch_add(1);
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (g_rendezvous.load() < 2 && std::chrono::steady_clock::now() < until)
      std::this_thread::yield();
    if (g_rendezvous.load() >= 2) g_met.fetch_add(1);
    ctx.finish();
  }
};

// Counts callbacks that overlap with another callback of the same instance.
class OverlapProbe final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.input<dfg::msg::Scalar>("a").default_queue(1000);
    c.input<dfg::msg::Scalar>("b").default_queue(1000);
    c.service<dfg::msg::Scalar, dfg::msg::Scalar>("poke", &OverlapProbe::poke);
  }
  explicit OverlapProbe(const dfg::Params&) {}
  void process(dfg::Context& ctx) override { enter_leave(ctx); }
  dfg::msg::Scalar poke(dfg::Context& ctx, const dfg::msg::Scalar& q) {
    enter_leave(ctx);
    return q;
  }

 private:
  void enter_leave(dfg::Context& ctx) {
    if (active_.fetch_add(1) != 0) ctx.count("overlap");
    ctx.count("calls");
    auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
    while (std::chrono::steady_clock::now() < until) {
    }
    active_.fetch_sub(1);
  }
  std::atomic<int> active_{0};
};

class Poker final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.input<dfg::msg::Scalar>("in").default_queue(1000);
    c.client<dfg::msg::Scalar, dfg::msg::Scalar>("poke");
  }
  explicit Poker(const dfg::Params&) {}
  void process(dfg::Context& ctx) override {
    auto r = ctx.call<dfg::msg::Scalar>("poke", *ctx.input<dfg::msg::Scalar>("in"),
                                        dfg::from_seconds(5));
    if (!r) ctx.count("failed");
  }
};

// A source whose 1 ms timer fires while its callback (3 ms) still runs: the timer thread counts
// overruns while the node counts its own ticks.
class BusyTicker final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.source();
    c.output<dfg::msg::Scalar>("out");
  }
  explicit BusyTicker(const dfg::Params&) {}
  void start(dfg::Context& ctx) override { ctx.every("tick", dfg::from_seconds(0.001)); }
  void process(dfg::Context& ctx) override {
    ctx.count("ticks");
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    if (++ticks_ == 20) ctx.finish();
  }

 private:
  int ticks_ = 0;
};

// Observes the value of each Scalar it gets, in ms, as a duration: Context::observe.
class Observer final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) { c.input<dfg::msg::Scalar>("in").default_queue(1000); }
  explicit Observer(const dfg::Params&) {}
  void process(dfg::Context& ctx) override {
    ctx.observe("value_ms", dfg::from_millis(ctx.input<dfg::msg::Scalar>("in")->value));
  }
};

const dfg::Catalog& catalog() {
  static const dfg::Catalog c = [] {
    dfg::Catalog cat = dfg::test::test_catalog();
    cat.add(DFG_TYPE(Rendezvous, "rendezvous"), "test");
    cat.add(DFG_TYPE(OverlapProbe, "overlap_probe"), "test");
    cat.add(DFG_TYPE(Poker, "poker"), "test");
    cat.add(DFG_TYPE(BusyTicker, "busy_ticker"), "test");
    cat.add(DFG_TYPE(Observer, "observer"), "test");
    return cat;
  }();
  return c;
}

dfg::GraphSpec graph(const std::string& text, std::vector<std::string> set = {}) {
  return dfg::load_graph_text(text, "test.yaml", catalog(), {std::move(set)});
}

/// Runs the graph with its log written into `log`.
dfg::RunResult run_logged(const dfg::GraphSpec& g, std::ostringstream& log) {
  dfg::RunOptions o;
  o.log_sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log);
  return dfg::Executor(g, catalog(), o).run();
}

const dfg::NodeMetrics& metrics_of(const dfg::RunResult& r, const std::string& id) {
  for (const auto& m : r.metrics)
    if (m.id == id) return m;
  throw std::runtime_error("no metrics for " + id);
}

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "/dfg_" + name + "_" + std::to_string(::getpid());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Executor, LargeMessageReachesTwoSubscribersAsTheSameObject) {
  auto g = graph(R"(graph: zero_copy
nodes:
  src: {type: blob_source, params: {count: 3, size: 8000000}}
  a: {type: blob_forward, inputs: {in: src/out}}
  b: {type: blob_forward, inputs: {in: src/out}}
)");
  dfg::Executor ex(g, catalog());
  std::vector<const dfg::Message*> sent, got_a, got_b;
  std::mutex mu;
  ex.tap("src", "out", [&](const dfg::MessagePtr& m) {
    std::lock_guard<std::mutex> l(mu);
    sent.push_back(m.get());
  });
  ex.tap("a", "out", [&](const dfg::MessagePtr& m) {
    std::lock_guard<std::mutex> l(mu);
    got_a.push_back(m.get());
  });
  ex.tap("b", "out", [&](const dfg::MessagePtr& m) {
    std::lock_guard<std::mutex> l(mu);
    got_b.push_back(m.get());
  });
  auto r = ex.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(sent.size(), 3u);
  EXPECT_EQ(got_a, sent);
  EXPECT_EQ(got_b, sent);
}

TEST(Executor, OneInputIsProcessedInArrivalOrder) {
  auto g = graph(R"(graph: order
nodes:
  c: {type: counter, params: {count: 500, rate_hz: 100000}}
  p: {type: order_probe, inputs: {x: c/out}}
)");
  dfg::Executor ex(g, catalog());
  std::vector<double> seen;
  ex.tap("p", "seen", [&](const dfg::MessagePtr& m) {
    seen.push_back(static_cast<const dfg::msg::Scalar&>(*m).value);
  });
  auto r = ex.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(seen.size(), 500u);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], static_cast<double>(i));
}

TEST(Executor, ANodeNeverRunsConcurrentlyWithItselfEvenWithServiceCalls) {
  auto g = graph(R"(graph: strands
nodes:
  c1: {type: counter, params: {count: 300, rate_hz: 20000}}
  c2: {type: counter, params: {count: 300, rate_hz: 20000}}
  probe: {type: overlap_probe, inputs: {a: c1/out, b: c2/out}}
  poker: {type: poker, inputs: {in: c2/out}, clients: {poke: probe/poke}}
)");
  dfg::RunOptions o;
  o.workers = 4;
  dfg::Executor ex(g, catalog(), o);
  auto r = ex.run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& m = metrics_of(r, "probe");
  EXPECT_EQ(m.counters.count("overlap"), 0u)
      << "callbacks overlapped " << m.counters.at("overlap") << " times";
  EXPECT_EQ(m.counters.at("calls"), 900);  // 300 + 300 inputs + 300 service calls
  EXPECT_EQ(metrics_of(r, "poker").counters.count("failed"), 0u);
}

// Found by ThreadSanitizer (tools/bootstrap.sh tsan): the timer thread counted an overrun in the
// node's counter map while the node's callback counted into the same map on a worker thread
// (different locks). Overruns are now a separate atomic, merged into the metrics at the end.
TEST(Executor, TimerOverrunsAndTheNodesOwnCountersDoNotRace) {
  auto g = graph("graph: overrun\nnodes:\n  t: {type: busy_ticker}\n");
  dfg::RunOptions o;
  o.workers = 2;
  auto r = dfg::Executor(g, catalog(), o).run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& m = metrics_of(r, "t");
  EXPECT_EQ(m.counters.at("ticks"), 20);
  ASSERT_TRUE(m.counters.count("timer_overrun"));
  EXPECT_GT(m.counters.at("timer_overrun"), 0);  // 1 ms period, 3 ms callbacks
}

TEST(Executor, DifferentNodesRunInParallel) {
  g_rendezvous = 0;
  g_met = 0;
  auto g = graph("graph: parallel\nnodes:\n  a: {type: rendezvous}\n  b: {type: rendezvous}\n");
  dfg::RunOptions o;
  o.workers = 2;
  auto r = dfg::Executor(g, catalog(), o).run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(g_met.load(), 2) << "the two nodes never ran at the same time";
}

// Deterministic clock: counter at 1 kHz (t = 1..20 ms) into `slow`, whose callbacks take 20 ms of
// simulated time (latency model) and whose queue holds 2. Exact arithmetic of what passes:
TEST(Executor, QueuePoliciesUnderLoadCountEveryDrop) {
  const std::string text = R"(graph: policies
clock: deterministic
nodes:
  c: {type: counter, params: {count: 20, rate_hz: 1000}}
  slow:
    type: slow
    inputs: {in: {from: c/out, queue: 2, policy: POLICY}}
    params: {cost_ms: 0}
    latency: 0.02
  sink: {type: printer, inputs: {in: slow/out}, params: {every: 0}}
)";
  auto run = [&](const std::string& policy) {
    std::string t = text;
    t.replace(t.find("POLICY"), 6, policy);
    auto r = dfg::Executor(graph(t), catalog()).run();
    EXPECT_TRUE(r.ok) << r.error;
    return r;
  };
  {  // #1 runs at once; #2..#20 arrive while it is busy: the queue keeps the newest two
    auto r = run("drop_oldest");
    const auto& slow = metrics_of(r, "slow");
    EXPECT_EQ(slow.inputs[0].received, 20);
    EXPECT_EQ(slow.inputs[0].dropped, 17);
    EXPECT_EQ(slow.outputs[0].published, 3);
  }
  {  // the queue keeps the oldest two (#2, #3)
    auto r = run("drop_newest");
    EXPECT_EQ(metrics_of(r, "slow").inputs[0].dropped, 17);
    EXPECT_EQ(metrics_of(r, "slow").outputs[0].published, 3);
  }
  {  // nothing is lost: the counter is held back instead
    auto r = run("block");
    EXPECT_EQ(metrics_of(r, "slow").inputs[0].dropped, 0);
    EXPECT_EQ(metrics_of(r, "slow").outputs[0].published, 20);
    EXPECT_EQ(metrics_of(r, "sink").inputs[0].received, 20);
    EXPECT_GT(r.end_time, dfg::from_seconds(0.35));  // 20 x 20 ms of work
  }
}

TEST(Executor, DeterministicRunsAreIdentical) {
  const std::string out1 = temp_path("det1"), out2 = temp_path("det2");
  const std::string text = R"(graph: determinism
clock: deterministic
nodes:
  c: {type: counter, params: {count: 200, rate_hz: 170}}
  fast: {type: scale, inputs: {in: c/out}, params: {factor: 3}, latency: 0.001}
  slow:
    type: slow
    inputs: {in: {from: c/out, queue: 3}}
    params: {cost_ms: 0}
    latency: 0.013
  add: {type: adder, inputs: {a: fast/out, b: slow/out}}
  total: {type: accumulator, inputs: {in: add/sum}}
  monitor: {type: monitor, clients: {total: total/total}, params: {rate_hz: 7}}
  log: {type: printer, inputs: {in: monitor/reply}, params: {every: 0, file: OUT}}
  log_sum: {type: printer, inputs: {in: add/sum}, params: {every: 0, file: OUT_SUM}}
)";
  auto run = [&](const std::string& out) {
    std::string t = text;
    t.replace(t.find("OUT_SUM"), 7, out + ".sum");
    t.replace(t.find("OUT"), 3, out);
    auto r = dfg::Executor(graph(t), catalog()).run();
    EXPECT_TRUE(r.ok) << r.error;
    return r;
  };
  auto r1 = run(out1);
  auto r2 = run(out2);
  const std::string a = read_file(out1), b = read_file(out2);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_EQ(read_file(out1 + ".sum"), read_file(out2 + ".sum"));
  EXPECT_GT(metrics_of(r1, "slow").inputs[0].dropped, 0);  // the run is interesting: drops happen
  EXPECT_GT(metrics_of(r1, "add").inputs[0].unmatched, 0);
  for (std::size_t i = 0; i < r1.metrics.size(); ++i) {
    EXPECT_EQ(r1.metrics[i].inputs.size(), r2.metrics[i].inputs.size());
    for (std::size_t k = 0; k < r1.metrics[i].inputs.size(); ++k) {
      EXPECT_EQ(r1.metrics[i].inputs[k].received, r2.metrics[i].inputs[k].received);
      EXPECT_EQ(r1.metrics[i].inputs[k].dropped, r2.metrics[i].inputs[k].dropped);
    }
  }
  EXPECT_EQ(r1.end_time, r2.end_time);
  std::remove(out1.c_str());
  std::remove(out2.c_str());
}

TEST(Executor, DeterministicClockStampsAreExact) {
  const std::string out = temp_path("stamps");
  auto g = graph(
      "graph: t\nclock: deterministic\nnodes:\n  c: {type: counter, params: {count: 4, rate_hz: "
      "10}}\n"
      "  p: {type: printer, inputs: {in: c/out}, params: {every: 0, file: " +
      out + "}}\n");
  auto r = dfg::Executor(g, catalog()).run();
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(read_file(out), "100000000 1 0\n200000000 2 1\n300000000 3 2\n400000000 4 3\n");
  EXPECT_EQ(r.stop_reason, "sources finished");
  std::remove(out.c_str());
}

TEST(Executor, ExactStampJoinInTheGraph) {
  auto g = graph(R"(graph: join
nodes:
  c: {type: counter, params: {count: 50, rate_hz: 5000}}
  x3: {type: scale, inputs: {in: c/out}, params: {factor: 3}}
  add: {type: adder, inputs: {a: x3/out, b: c/out}}
)");
  dfg::Executor ex(g, catalog());
  std::vector<double> sums;
  ex.tap("add", "sum", [&](const dfg::MessagePtr& m) {
    sums.push_back(static_cast<const dfg::msg::Scalar&>(*m).value);
  });
  auto r = ex.run();
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(sums.size(), 50u);
  for (std::size_t i = 0; i < sums.size(); ++i) EXPECT_EQ(sums[i], 4.0 * static_cast<double>(i));
}

TEST(Executor, ServiceCallsReturnRepliesOrTimeOut) {
  const std::string text = R"(graph: services
nodes:
  # the counter runs 0.5 s: the graph must outlive the monitor's 5 calls (0.1 s at 50 Hz)
  c: {type: counter, params: {count: 50, rate_hz: 100}}
  total: {type: accumulator, inputs: {in: c/out}, params: {service_cost_ms: COST}}
  monitor: {type: monitor, clients: {total: total/total},
            params: {rate_hz: 50, timeout_ms: TIMEOUT, count: 5}}
)";
  // Wall clock: the fast case gets a timeout no scheduling hiccup on a loaded machine reaches;
  // the slow case's replies take 60 ms of sleep, always past its 20 ms timeout.
  auto run = [&](const std::string& cost, const std::string& timeout) {
    std::string t = text;
    t.replace(t.find("COST"), 4, cost);
    t.replace(t.find("TIMEOUT"), 7, timeout);
    auto r = dfg::Executor(graph(t), catalog()).run();
    EXPECT_TRUE(r.ok) << r.error;
    return metrics_of(r, "monitor");
  };
  auto fast = run("0", "2000");
  EXPECT_EQ(fast.outputs[0].published, 5);
  EXPECT_EQ(fast.counters.count("call_timeout"), 0u);
  auto slow = run("60", "20");  // every reply takes 60 ms; the client waits 20 ms
  EXPECT_EQ(slow.outputs[0].published, 0);
  EXPECT_EQ(slow.counters.at("call_timeout"), 5);
}

TEST(Executor, UnwiredClientIsUnavailable) {
  auto r = dfg::Executor(graph("graph: t\nclock: deterministic\nduration: 1\nnodes:\n  m: {type: "
                               "monitor, params: {count: 2}}\n"),
                         catalog())
               .run();
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(metrics_of(r, "m").counters.at("call_unavailable"), 2);
}

TEST(Executor, ErrorPolicyStopReportsTheNodeAndTheException) {
  auto g = graph(R"(graph: t
clock: deterministic
nodes:
  c: {type: counter, params: {count: 10}}
  s: {type: slow, inputs: {in: c/out}, params: {cost_ms: 0, fail_every: 3}}
)");
  auto r = dfg::Executor(g, catalog()).run();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "node 's' (slow) threw in process(in): failing on purpose on message 3");
  EXPECT_EQ(metrics_of(r, "s").errors, 1);
}

TEST(Executor, ErrorPolicyDropCountsAndGoesOn) {
  auto g = graph(R"(graph: t
clock: deterministic
on_error: drop
nodes:
  c: {type: counter, params: {count: 10}}
  s: {type: slow, inputs: {in: c/out}, params: {cost_ms: 0, fail_every: 3}}
)");
  auto r = dfg::Executor(g, catalog()).run();
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metrics_of(r, "s").errors, 3);
  EXPECT_EQ(metrics_of(r, "s").outputs[0].published, 7);
}

TEST(Executor, StartFailureIsReportedAndNothingRuns) {
  auto g = graph(
      "graph: t\nnodes:\n  c: {type: counter}\n  p: {type: printer, inputs: {in: c/out}, params: "
      "{file: /nonexistent/dir/x}}\n");
  auto r = dfg::Executor(g, catalog()).run();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("node 'p' (printer) failed to start: cannot write '/nonexistent/dir/x'"),
            std::string::npos)
      << r.error;
  EXPECT_EQ(metrics_of(r, "c").outputs[0].published, 0);
}

TEST(Executor, StopRequestDrainsAndCallsStop) {
  const std::string out = temp_path("stop");
  auto g = graph(
      "graph: t\nnodes:\n  c: {type: counter, params: {count: 0, rate_hz: 1000}}\n"
      "  p: {type: printer, inputs: {in: c/out}, params: {every: 0, file: " +
      out + "}}\n");
  dfg::Executor ex(g, catalog());
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ex.request_stop();
  });
  auto r = ex.run();
  stopper.join();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.stop_reason, "stop requested");
  auto published = metrics_of(r, "c").outputs[0].published;
  EXPECT_GT(published, 10);
  // drained: every value published reached the file, which stop() closed
  std::string text = read_file(out);
  EXPECT_EQ(static_cast<std::int64_t>(std::count(text.begin(), text.end(), '\n')), published);
  std::remove(out.c_str());
}

TEST(Executor, DurationEndsAnEndlessGraph) {
  auto g = graph(
      "graph: t\nclock: deterministic\nnodes:\n  c: {type: counter, params: {count: 0, rate_hz: "
      "10}}\n");
  dfg::RunOptions o;
  o.duration = 2.0;
  auto r = dfg::Executor(g, catalog(), o).run();
  EXPECT_EQ(r.stop_reason, "duration reached");
  EXPECT_EQ(metrics_of(r, "c").outputs[0].published,
            21);  // t = 0.1 .. 2.1 s (from the first event)
}

TEST(Executor, TraceIsChromeTraceEventJson) {
  const std::string path = temp_path("trace.json");
  auto g = graph(
      "graph: t\nnodes:\n  c: {type: counter, params: {count: 5, rate_hz: 1000}}\n  s: {type: "
      "scale, inputs: {in: c/out}}\n");
  dfg::RunOptions o;
  o.trace_path = path;
  auto r = dfg::Executor(g, catalog(), o).run();
  ASSERT_TRUE(r.ok);
  auto doc = nlohmann::json::parse(read_file(path));
  int spans = 0, scale_spans = 0;
  for (const auto& e : doc["traceEvents"]) {
    if (e["ph"] != "X") continue;
    ++spans;
    EXPECT_TRUE(e.contains("ts") && e.contains("dur") && e.contains("tid"));
    if (e["args"]["node"] == "s") {
      ++scale_spans;
      EXPECT_EQ(e["name"], "s:in");
      EXPECT_EQ(e["args"]["port"], "in");
    }
  }
  EXPECT_EQ(spans, 10);
  EXPECT_EQ(scale_spans, 5);
  std::remove(path.c_str());
}

TEST(Executor, MetricsNowIsReadableWhileTheGraphRuns) {
  // what `dfg run --metrics` writes periodically: figures that grow while the graph runs, read
  // from another thread (the TSan build checks that this reads each node on its strand)
  auto g = graph(
      "graph: t\nnodes:\n  c: {type: counter, params: {count: 0, rate_hz: 1000}}\n  s: {type: "
      "scale, inputs: {in: c/out}}\n");
  dfg::RunOptions o;
  o.duration = 30.0;  // ended by request_stop() below, long before
  dfg::Executor ex(g, catalog(), o);
  EXPECT_TRUE(ex.metrics_now().empty());  // not built yet
  std::int64_t seen_published = 0, seen_received = 0;
  std::thread reader([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < until) {
      for (const auto& m : ex.metrics_now()) {
        if (m.id == "c") seen_published = m.outputs.at(0).published;
        if (m.id == "s") seen_received = m.inputs.at(0).received;
      }
      if (seen_published >= 50 && seen_received >= 50) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ex.request_stop("enough seen");
  });
  auto r = ex.run();
  reader.join();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.stop_reason, "enough seen");
  EXPECT_GE(seen_published, 50);
  EXPECT_GE(seen_received, 50);
  // never more than the final figures
  EXPECT_LE(seen_published, metrics_of(r, "c").outputs[0].published);
  EXPECT_LE(seen_received, metrics_of(r, "s").inputs[0].received);
}

TEST(Executor, FeedbackLoopsAreAllowed) {
  // counter -> probe -> scale -> back into probe (the controller -> drone source loop's shape)
  auto g = graph(R"(graph: loop
clock: deterministic
nodes:
  c: {type: counter, params: {count: 10}}
  probe: {type: order_probe, inputs: {x: c/out, y: back/out}}
  back: {type: scale, inputs: {in: probe/seen}, latency: 0.001}
)");
  auto r = dfg::Executor(g, catalog()).run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metrics_of(r, "probe").counters.at("fed_back"), 10);
}

TEST(Harness, LatestSyncGivesTheNewestOfTheOtherInput) {
  dfg::Catalog c = dfg::test::test_catalog();
  auto r = dfg::testing::NodeRunner::create(c, "latest_join");
  dfg::msg::Scalar s;
  s.stamp = 1;
  s.value = 0;
  r.push("trigger", s);  // nothing on 'latest' yet
  r.step();
  s.value = 5;
  r.push("latest", s);
  s.value = 7;
  r.push("latest", s);  // only the newest counts
  r.push("trigger", s);
  r.step();
  auto out = r.outputs<dfg::msg::Scalar>("out");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0]->value, -1.0);
  EXPECT_EQ(out[1]->value, 7.0);
}

// A node whose callback runs longer than its `watchdog:` is reported by name (log and the
// counter "watchdog_expired", once per callback) while the graph runs on; a node within its
// watchdog is not reported.
TEST(Executor, WatchdogReportsAHungCallbackByName) {
  auto g = graph(R"(graph: t
clock: wall
nodes:
  c: {type: counter, params: {count: 3, rate_hz: 100}}
  hung: {type: slow, inputs: {in: c/out}, params: {cost_ms: 300}, watchdog: 0.1}
  fine: {type: slow, inputs: {in: c/out}, params: {cost_ms: 300}, watchdog: 2}
)");
  std::ostringstream log;
  auto r = run_logged(g, log);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metrics_of(r, "hung").outputs[0].published, 3) << "the graph runs on";
  EXPECT_EQ(metrics_of(r, "hung").counters.count("watchdog_expired")
                ? metrics_of(r, "hung").counters.at("watchdog_expired")
                : 0,
            3);
  EXPECT_EQ(metrics_of(r, "fine").counters.count("watchdog_expired"), 0u);
  EXPECT_NE(log.str().find("watchdog: node 'hung' (slow) has been in process(in)"),
            std::string::npos)
      << log.str();
  EXPECT_EQ(log.str().find("node 'fine'"), std::string::npos) << log.str();
}

TEST(Executor, WatchdogMustBePositive) {
  try {
    graph("graph: t\nnodes:\n  c: {type: counter, watchdog: 0}\n");
    FAIL() << "a watchdog of 0 s was accepted";
  } catch (const dfg::GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("watchdog"), std::string::npos) << e.what();
  }
}

// A message left in an exact-stamp group without a partner (here b's 11th value; a sends 10) is
// no work: the deterministic run ends when the sources finish, although a non-source timer (the
// monitor's) would give it events forever, and the leftover is counted as unmatched with a
// warning. Before, the queued message kept the run alive without end.
TEST(Executor, AnUnmatchedLeftoverDoesNotKeepADeterministicRunAlive) {
  auto g = graph(R"(graph: t
clock: deterministic
nodes:
  a: {type: counter, params: {count: 10, rate_hz: 10}}
  b: {type: counter, params: {count: 11, rate_hz: 10}}
  add: {type: adder, inputs: {a: a/out, b: b/out}}
  total: {type: accumulator, inputs: {in: add/sum}}
  monitor: {type: monitor, clients: {total: total/total}, params: {rate_hz: 20}}
)");
  std::ostringstream log;
  auto r = run_logged(g, log);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.stop_reason, "sources finished");
  EXPECT_LT(r.end_time, dfg::from_seconds(5.0)) << "simulated time ran on";
  const auto& add = metrics_of(r, "add");
  EXPECT_EQ(add.outputs[0].published, 10);
  ASSERT_EQ(add.inputs.size(), 2u);
  EXPECT_EQ(add.inputs[1].unmatched, 1) << "b's 11th value";
  EXPECT_NE(log.str().find("left in exact-stamp groups without a partner"), std::string::npos)
      << log.str();
}

// The wall clock, a stop (duration) while a slow node's queue is full, and a drain timeout
// shorter than the queue needs: what is still queued at the end is counted (left_at_stop, in
// the metrics, the summary's drops and a warning), so that every message received is accounted
// for. Before, those messages vanished without a count.
TEST(Executor, MessagesStillQueuedAfterTheDrainTimeoutAreCounted) {
  auto g = graph(R"(graph: t
nodes:
  c: {type: counter, params: {count: 0, rate_hz: 500}}
  slow:
    type: slow
    inputs: {in: {from: c/out, queue: 64, policy: drop_oldest}}
    params: {cost_ms: 40}
  sink: {type: printer, inputs: {in: slow/out}, params: {every: 0}}
)");
  std::ostringstream log;
  dfg::RunOptions o;
  o.clock = dfg::ClockKind::kWall;
  o.duration = 0.3;
  o.drain_timeout = 0.1;
  o.log_sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log);
  auto r = dfg::Executor(g, catalog(), o).run();
  EXPECT_TRUE(r.ok) << r.error;
  const auto& in = metrics_of(r, "slow").inputs.at(0);
  RecordProperty("left_at_stop", static_cast<int>(in.left_at_stop));
  EXPECT_GT(in.left_at_stop, 10) << "the queue filled at 500/s against 25/s processed";
  // 40 ms per message can process at most 10 in 0.4 s: the backlog was not worked off after
  // the drain timeout (it was, 32 callbacks per turn, before: 72 messages, 3 s)
  EXPECT_LE(metrics_of(r, "slow").outputs.at(0).published, 15);
  EXPECT_EQ(in.received, metrics_of(r, "slow").outputs.at(0).published + in.dropped + in.unmatched +
                             in.left_at_stop);
  EXPECT_NE(log.str().find("still queued when the run ended (drain timeout)"), std::string::npos)
      << log.str();
  EXPECT_NE(dfg::format_metrics_json(r, {}).find("\"left_at_stop\""), std::string::npos);
}

// A node's own distributions (Context::observe): count, quantiles and max in the metrics, the
// table `dfg run` prints and the JSON of --metrics; a node that observed nothing has none.
TEST(Executor, ObservedDurationsAreInTheMetricsTableAndJson) {
  auto g = graph(R"(graph: t
nodes:
  c: {type: counter, params: {count: 100, rate_hz: 1000, start: 1}}
  o: {type: observer, inputs: {in: c/out}}
)");
  std::ostringstream log;
  auto r = run_logged(g, log);
  ASSERT_TRUE(r.ok) << r.error;
  const auto& m = metrics_of(r, "o");
  ASSERT_EQ(m.observed.count("value_ms"), 1u);
  const auto& v = m.observed.at("value_ms");
  EXPECT_EQ(v.count, 100);
  // the counter sends 1..100 (ms here); quantiles are bucket lower edges (~3 %)
  EXPECT_NEAR(dfg::to_seconds(v.p50), 0.050, 0.050 * 0.04);
  EXPECT_NEAR(dfg::to_seconds(v.p99), 0.099, 0.099 * 0.04);
  EXPECT_EQ(v.max, dfg::from_millis(100));
  EXPECT_TRUE(metrics_of(r, "c").observed.empty());
  const std::string table = dfg::format_metrics(r.metrics);
  EXPECT_NE(table.find("value_ms"), std::string::npos) << table;
  EXPECT_NE(table.find("n 100"), std::string::npos) << table;
  auto j = nlohmann::json::parse(dfg::format_metrics_json(r, {}));
  bool found = false;
  for (const auto& n : j["nodes"])
    if (n["id"] == "o") {
      found = true;
      EXPECT_EQ(n["observed"]["value_ms"]["count"], 100);
      EXPECT_EQ(n["observed"]["value_ms"]["max_ns"], dfg::from_millis(100));
    } else {
      EXPECT_TRUE(n["observed"].empty()) << n.dump();
    }
  EXPECT_TRUE(found);
}
