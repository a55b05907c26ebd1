#include "dfg_view/graph_view.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "dfg/node.hpp"
#include "dfg_view/ros2_types.hpp"

namespace dfg::view {

struct GraphView::State {
  struct Output {
    std::string node, port;
    std::unique_ptr<OutputView> view;
    std::vector<std::uint32_t> ids;  ///< the sink's channel id of each of view's channels
    bool always = false;             ///< handed over unwatched (a pose's path)
  };
  struct Item {
    std::size_t output = 0;
    MessagePtr message;
    Nanos log_time = 0;
  };

  ViewSink* sink = nullptr;
  GraphViewOptions o;
  std::vector<Output> outputs;
  std::int64_t metrics_id = -1;
  Executor* ex = nullptr;

  std::mutex mu;  // the queue; in synchronous mode also the conversion
  std::condition_variable cv;
  std::deque<Item> queue;
  bool stopping = false;
  std::thread worker;

  // The run's clock as last seen by a tap (the view's thread must not read the executor's
  // simulated clock, which only the scheduler's thread may).
  std::atomic<Nanos> last_now{0};
  std::atomic<std::uint64_t> converted{0}, dropped{0}, failed{0};
  std::mutex error_mu;
  std::string last_error;

  bool wanted(const Output& out) const {
    for (auto id : out.ids)
      if (sink->wants(id)) return true;
    return false;
  }

  void convert(Output& out, const Message& m, Nanos log_time) {
    try {
      out.view->convert(
          m, [&](std::size_t k) { return sink->wants(out.ids[k]); },
          [&](std::size_t k, std::vector<std::uint8_t> bytes) {
            sink->write(out.ids[k], m.stamp, log_time, std::move(bytes));
          });
      ++converted;
    } catch (const std::exception& e) {
      ++failed;
      std::lock_guard<std::mutex> lock(error_mu);
      last_error = out.node + "/" + out.port + ": " + e.what();
    }
  }

  void run_worker() {
    using Clock = std::chrono::steady_clock;
    auto next_tick = Clock::now();
    auto next_metrics = Clock::now();
    std::unique_lock<std::mutex> lock(mu);
    while (!stopping) {
      cv.wait_until(lock, next_tick, [&] { return stopping || !queue.empty(); });
      if (stopping) break;
      while (!queue.empty()) {
        Item item = std::move(queue.front());
        queue.pop_front();
        lock.unlock();
        convert(outputs[item.output], *item.message, item.log_time);
        item.message.reset();  // released off the lock
        lock.lock();
        if (stopping) return;
      }
      const auto now = Clock::now();
      if (now < next_tick) continue;
      next_tick = now + std::chrono::milliseconds(100);
      lock.unlock();
      sink->tick(last_now);
      if (metrics_id >= 0 && now >= next_metrics) {
        next_metrics = now + std::chrono::nanoseconds(o.metrics_period);
        const auto id = static_cast<std::uint32_t>(metrics_id);
        if (sink->wants(id)) {
          const Nanos t = last_now;
          sink->write(id, t, t, ros2::metrics(t, ex->metrics_now()));
        }
      }
      lock.lock();
    }
  }
};

GraphView::GraphView(const GraphSpec& graph, const Catalog& catalog, ViewSink& sink,
                     GraphViewOptions options)
    : state_(std::make_shared<State>()) {
  auto& s = *state_;
  s.sink = &sink;
  s.o = std::move(options);
  std::map<std::string, std::uint32_t> ids;  // topic -> channel (the shared /tf)
  for (const auto& n : graph.nodes) {
    if (!s.o.host.empty() && !n.host.empty() && n.host != s.o.host) continue;
    const NodeType* t = catalog.find(n.type);
    if (!t) continue;
    for (const auto& port : t->contract.outputs()) {
      auto view = make_output_view(port.type, n.id, port.name, s.o.view);
      if (!view) {
        not_viewed_.push_back(n.id + "/" + port.name + " (" + port.type + ")");
        continue;
      }
      State::Output out;
      out.node = n.id;
      out.port = port.name;
      out.always = port.type == "dfg.msg.Pose";
      for (const auto& ch : view->channels()) {
        auto it = ids.find(ch.topic);
        if (it == ids.end()) it = ids.emplace(ch.topic, sink.add_channel(ch)).first;
        out.ids.push_back(it->second);
      }
      out.view = std::move(view);
      s.outputs.push_back(std::move(out));
    }
  }
  if (s.outputs.empty()) throw std::runtime_error("nothing to view: no output of a viewable type");
  if (s.o.metrics_period > 0)
    s.metrics_id = sink.add_channel({"/dfg/metrics", &ros2::metrics_schema()});
}

GraphView::~GraphView() { close(); }

void GraphView::attach(Executor& ex) {
  auto& s = *state_;
  if (s.ex) throw std::logic_error("GraphView::attach() twice");
  s.ex = &ex;
  // The run's clock before it starts (read here, before the scheduler's thread runs): a client
  // that connects before the first message (--view-wait) is told the time at once, so that its
  // timeline starts at the run's start and not at 0 (Lichtblick takes the time it has when it
  // learns of the server as the start of its plots).
  s.last_now = ex.now();
  s.sink->tick(s.last_now);
  for (std::size_t k = 0; k < s.outputs.size(); ++k) {
    const auto& out = s.outputs[k];
    std::weak_ptr<State> weak = state_;
    ex.tap(out.node, out.port, [weak, k, &ex](const MessagePtr& m) {
      auto st = weak.lock();
      if (!st || !m) return;
      auto& o = st->outputs[k];
      if (!st->o.asynchronous) {
        // The clock is read under the lock so that log times never go backwards in a file.
        std::lock_guard<std::mutex> lock(st->mu);
        const Nanos now = ex.now();
        st->last_now = now;
        if (!st->stopping) st->convert(o, *m, now);
        return;
      }
      const Nanos now = ex.now();
      st->last_now = now;
      if (!o.always && !st->wanted(o)) return;  // unwatched: costs a few atomic loads
      {
        std::lock_guard<std::mutex> lock(st->mu);
        if (st->stopping) return;
        if (st->queue.size() >= st->o.queue) {
          st->queue.pop_front();
          ++st->dropped;
        }
        st->queue.push_back({k, m, now});
      }
      st->cv.notify_one();
    });
  }
  if (s.o.asynchronous) s.worker = std::thread([st = state_] { st->run_worker(); });
}

void GraphView::close() {
  auto& s = *state_;
  {
    std::lock_guard<std::mutex> lock(s.mu);
    s.stopping = true;
    s.queue.clear();
  }
  s.cv.notify_all();
  if (s.worker.joinable()) s.worker.join();
}

std::size_t GraphView::channels() const {
  std::set<std::uint32_t> ids;
  if (state_->metrics_id >= 0) ids.insert(static_cast<std::uint32_t>(state_->metrics_id));
  for (const auto& o : state_->outputs) ids.insert(o.ids.begin(), o.ids.end());
  return ids.size();
}

GraphViewStats GraphView::stats() const {
  GraphViewStats r;
  r.converted = state_->converted;
  r.dropped = state_->dropped;
  r.failed = state_->failed;
  std::lock_guard<std::mutex> lock(state_->error_mu);
  r.last_error = state_->last_error;
  return r;
}

}  // namespace dfg::view
