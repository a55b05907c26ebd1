// In-process messaging: dfg's hop against a bare std::mutex + std::condition_variable queue
// handing over the same std::shared_ptr, side by side in one run.
//
//   latency:    one message every 200 us (so every hop includes a thread wake-up), median of
//               (consumer start - producer publish) over 2000 messages
//   throughput: bursts of 5000 messages every 1 ms, rate measured at the sink from the first to
//               the last message
// Both for one hop (Arg 1) and for a chain of 10 nodes (Arg 9: 9 hops); latency is per hop.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/node.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Ping : dfg::Message {
  static constexpr std::string_view kTypeName = "dfg.bench.Ping";
  std::int64_t sent_ns = 0;
};

// What the sink saw; one per benchmark run (benchmark-local, not shared between graphs).
struct SinkLog {
  std::vector<std::int64_t> latencies;
  std::atomic<std::int64_t> received{0};
  std::int64_t first_ns = 0, last_ns = 0;  // receive times, for the streaming rate
  void got(std::int64_t sent_ns) {
    std::int64_t t = now_ns();
    if (latencies.size() < latencies.capacity()) latencies.push_back(t - sent_ns);
    if (received.fetch_add(1, std::memory_order_relaxed) == 0) first_ns = t;
    last_ns = t;
  }
  double rate() const {
    return last_ns > first_ns ? static_cast<double>(received.load() - 1) /
                                    (static_cast<double>(last_ns - first_ns) * 1e-9)
                              : 0;
  }
};
SinkLog* g_log = nullptr;

class PingSource final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.source();
    c.output<Ping>("out");
    c.param<int>("count", 2000, "messages");
    c.param<int>("burst", 1, "messages per timer tick");
    c.param<double>("period_us", 200.0, "timer period");
  }
  explicit PingSource(const dfg::Params& p)
      : count_(p.get<int>("count")),
        burst_(p.get<int>("burst")),
        period_(dfg::from_seconds(p.get<double>("period_us") * 1e-6)) {}
  void start(dfg::Context& ctx) override { ctx.every("tick", period_); }
  void process(dfg::Context& ctx) override {
    for (int i = 0; i < burst_ && sent_ < count_; ++i, ++sent_) {
      auto p = std::make_shared<Ping>();
      p->sent_ns = now_ns();
      ctx.publish("out", std::shared_ptr<const Ping>(std::move(p)));
    }
    if (sent_ >= count_) ctx.finish();
  }

 private:
  int count_, burst_, sent_ = 0;
  dfg::Nanos period_;
};

class PingForward final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.input<Ping>("in").default_queue(100000);
    c.output<Ping>("out");
  }
  explicit PingForward(const dfg::Params&) {}
  void process(dfg::Context& ctx) override { ctx.publish("out", ctx.input<Ping>("in")); }
};

class PingSink final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) { c.input<Ping>("in").default_queue(100000); }
  explicit PingSink(const dfg::Params&) {}
  void process(dfg::Context& ctx) override { g_log->got(ctx.input<Ping>("in")->sent_ns); }
};

const dfg::Catalog& catalog() {
  static const dfg::Catalog c = [] {
    dfg::Catalog cat;
    cat.add(DFG_TYPE(PingSource, "ping_source"));
    cat.add(DFG_TYPE(PingForward, "ping_forward"));
    cat.add(DFG_TYPE(PingSink, "ping_sink"));
    return cat;
  }();
  return c;
}

std::string chain_graph(int hops, int count, int burst, double period_us) {
  std::string g =
      "graph: chain\nnodes:\n  src: {type: ping_source, params: {count: " + std::to_string(count) +
      ", burst: " + std::to_string(burst) + ", period_us: " + std::to_string(period_us) + "}}\n";
  std::string prev = "src";
  for (int i = 1; i < hops; ++i) {
    std::string id = "f" + std::to_string(i);
    g += "  " + id + ": {type: ping_forward, inputs: {in: " + prev + "/out}}\n";
    prev = id;
  }
  g += "  sink: {type: ping_sink, inputs: {in: " + prev + "/out}}\n";
  return g;
}

std::int64_t median(std::vector<std::int64_t> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// ---- bare baseline: threads joined by mutex + condition variable queues ----
struct BareQueue {
  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::shared_ptr<const Ping>> q;
  void push(std::shared_ptr<const Ping> p) {
    {
      std::lock_guard<std::mutex> l(mu);
      q.push_back(std::move(p));
    }
    cv.notify_one();
  }
  std::shared_ptr<const Ping> pop() {
    std::unique_lock<std::mutex> l(mu);
    cv.wait(l, [&] { return !q.empty(); });
    auto p = std::move(q.front());
    q.pop_front();
    return p;
  }
};

void run_bare(int hops, int count, int burst, std::int64_t period_ns, SinkLog& log) {
  std::vector<BareQueue> queues(static_cast<std::size_t>(hops));
  std::vector<std::thread> stages;
  for (int i = 0; i + 1 < hops; ++i)
    stages.emplace_back([&, i] {
      for (int k = 0; k < count; ++k) queues[i + 1].push(queues[i].pop());
    });
  std::thread sink([&] {
    for (int k = 0; k < count; ++k) {
      log.got(queues[hops - 1].pop()->sent_ns);
    }
  });
  auto next = Clock::now();
  for (int sent = 0; sent < count;) {
    std::this_thread::sleep_until(next);
    for (int b = 0; b < burst && sent < count; ++b, ++sent) {
      auto p = std::make_shared<Ping>();
      p->sent_ns = now_ns();
      queues[0].push(std::move(p));
    }
    next += std::chrono::nanoseconds(period_ns);
  }
  sink.join();
  for (auto& t : stages) t.join();
}

void report(benchmark::State& state, SinkLog& log, int hops, double seconds) {
  state.counters["median_hop_us"] =
      static_cast<double>(median(log.latencies)) / 1e3 / std::max(1, hops);
  state.counters["msgs_per_s"] = static_cast<double>(log.received.load()) / seconds;
}

void latency_case(benchmark::State& state, bool dfg_executor) {
  const int hops = static_cast<int>(state.range(0));
  const int count = 2000;
  for (auto _ : state) {
    SinkLog log;
    log.latencies.reserve(count);
    g_log = &log;
    auto t0 = Clock::now();
    if (dfg_executor) {
      auto g = dfg::load_graph_text(chain_graph(hops, count, 1, 200.0), "bench", catalog());
      dfg::RunOptions o;
      o.workers = 2;
      dfg::Executor(g, catalog(), o).run();
    } else {
      run_bare(hops, count, 1, 200'000, log);
    }
    double s = std::chrono::duration<double>(Clock::now() - t0).count();
    state.PauseTiming();
    report(state, log, hops, s);
    state.ResumeTiming();
  }
}

void throughput_case(benchmark::State& state, bool dfg_executor) {
  const int hops = static_cast<int>(state.range(0));
  const int count = 200'000;
  for (auto _ : state) {
    SinkLog log;
    g_log = &log;
    auto t0 = Clock::now();
    if (dfg_executor) {
      auto g = dfg::load_graph_text(chain_graph(hops, count, 5000, 1000.0), "bench", catalog());
      dfg::RunOptions o;
      o.workers = 2;
      dfg::Executor(g, catalog(), o).run();
    } else {
      run_bare(hops, count, 5000, 1'000'000, log);
    }
    (void)t0;
    // streaming rate at the sink, first to last message (excludes graph start-up and shutdown)
    state.counters["msgs_per_s"] = log.rate();
  }
}

void BM_Latency_Bare(benchmark::State& s) { latency_case(s, false); }
void BM_Latency_Dfg(benchmark::State& s) { latency_case(s, true); }
void BM_Throughput_Bare(benchmark::State& s) { throughput_case(s, false); }
void BM_Throughput_Dfg(benchmark::State& s) { throughput_case(s, true); }

BENCHMARK(BM_Latency_Bare)
    ->Arg(1)
    ->Arg(9)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Latency_Dfg)
    ->Arg(1)
    ->Arg(9)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Throughput_Bare)
    ->Arg(1)
    ->Arg(9)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Throughput_Dfg)
    ->Arg(1)
    ->Arg(9)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
