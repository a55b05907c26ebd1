// `dfg run`: one graph (or one host's part of it) in this process, until its sources finish,
// --duration passes, or SIGINT/SIGTERM.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <spdlog/sinks/stdout_color_sinks.h>

#include "commands.hpp"
#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"

// The optional parts of a run, each compiled in only when dfg was built with it: every
// #ifdef of `dfg run` is in this block.
#ifdef DFG_HAVE_DDS
#include "dfg/dds/exposure.hpp"
#include "dfg/dds/host_link.hpp"
#endif
#ifdef DFG_HAVE_RECORD
#include "dfg/record/record.hpp"
#endif
#ifdef DFG_HAVE_VIEW
#include "dfg_view/graph_view.hpp"
#include "dfg_view/view_recording.hpp"
#include "dfg_view/view_server.hpp"
#endif

namespace dfg::cli {

namespace {

const char* clock_name(const RunOptions& o, const GraphSpec& g) {
  return o.clock.value_or(g.clock) == ClockKind::kDeterministic ? "deterministic" : "wall";
}

/// The DDS host link (--host) and the MCAP recording (--record) of a run, in the order the run
/// needs them. An option this dfg was built without is an error (std::runtime_error) at
/// construction, before anything runs.
class RunExtensions {
 public:
  /// Adds the link's bookkeeping node to `g` and sets `o.step_clock` (--host, lockstep).
  RunExtensions(const RunArgs& args, GraphSpec& g, Catalog& catalog, RunOptions& o,
                const std::shared_ptr<spdlog::sinks::sink>& sink) {
#ifdef DFG_HAVE_DDS
    if (!args.host.empty()) {
      dds::LinkOptions lo;
      lo.log_sink = sink;
      // Under the deterministic clock the hosts take the same simulated instants together
      // (framework/dds/src/step_clock.hpp): every host of the graph must run so.
      lo.lockstep = o.clock.value_or(g.clock) == ClockKind::kDeterministic;
      link_ = std::make_unique<dds::HostLink>(g, catalog, args.host, lo);
      o.step_clock = link_->step_clock();  // nullptr unless lockstep and crossing
    }
    if (!g.expose.empty()) exposure_ = std::make_unique<dds::Exposure>(g, args.host, sink);
#else
    (void)sink;
    if (!args.host.empty())
      throw std::runtime_error(
          "--host needs the DDS transport, which this dfg was built without (install "
          "cyclonedds-dev and cyclonedds-tools, then rebuild)");
    if (!g.expose.empty())
      throw std::runtime_error(
          "exposing outputs (--expose, the graph's expose:) needs the DDS transport, which this "
          "dfg was built without (install cyclonedds-dev and cyclonedds-tools, then rebuild)");
#endif
#ifdef DFG_HAVE_VIEW
    if (args.view) {
      view::ServerOptions so;
      so.address = args.view_address;
      so.port = static_cast<std::uint16_t>(args.view_port);
      so.name = "dfg " + g.name + (args.host.empty() ? "" : " host " + args.host);
      view_server_ = std::make_unique<view::ViewServer>(so);
      view::GraphViewOptions vo;
      vo.view.jpeg_quality = args.jpeg_quality;
      vo.host = args.host;
      live_view_ = std::make_unique<view::GraphView>(g, catalog, *view_server_, vo);
    }
    if (!args.record.empty() && args.record_profile == "view") {
      if (!args.record_edges.empty())
        throw std::runtime_error("--edges: a view recording has every viewable output");
      record::McapWriterOptions mo;
      mo.compression = args.record_compression == "none" ? "" : args.record_compression;
      std::map<std::string, std::string> meta{{"clock", clock_name(o, g)},
                                              {"graph", g.file},
                                              {"graph_name", g.name},
                                              {"profile", "view"}};
      if (!args.host.empty()) meta["host"] = args.host;
      view_recording_ = std::make_unique<view::ViewRecording>(args.record, mo, meta);
      view::GraphViewOptions vo;
      vo.view.jpeg_quality = args.jpeg_quality;
      vo.host = args.host;
      vo.asynchronous = false;  // every message, in the order of the run
      vo.metrics_period = 0;    // wall-time figures would make two recordings differ
      recorded_view_ = std::make_unique<view::GraphView>(g, catalog, *view_recording_, vo);
    }
#else
    if (args.view || args.record_profile == "view")
      throw std::runtime_error(
          "the view (--view, --profile view) needs libwebsocketpp-dev and libasio-dev, which "
          "this dfg was built without (install them, then rebuild)");
#endif
#ifdef DFG_HAVE_RECORD
    if (!args.record.empty() && args.record_profile != "view") {
      record::RecordOptions ro;
      ro.edges = args.record_edges;
      ro.mcap.compression = args.record_compression == "none" ? "" : args.record_compression;
      ro.clock = clock_name(o, g);
      ro.host = args.host;
      recording_ = std::make_unique<record::Recording>(g, catalog, args.record, ro);
      for (const auto& s : recording_->skipped())
        std::fprintf(stderr, "note: not recorded (no DDS codec): %s\n", s.c_str());
    }
#else
    (void)catalog;
    if (!args.record.empty())
      throw std::runtime_error(
          "--record needs MCAP recording, which this dfg was built without (install "
          "cyclonedds-dev and libzstd-dev, then rebuild)");
#endif
  }

  /// The recorder's taps, on the built executor.
  void attach_recording(Executor& ex) {
#ifdef DFG_HAVE_RECORD
    if (recording_) recording_->attach(ex);
#endif
#ifdef DFG_HAVE_VIEW
    if (recorded_view_) recorded_view_->attach(ex);
#endif
    (void)ex;
  }
  /// The live view's taps and server; with --view-wait, waits for a client first.
  void attach_view(Executor& ex, const RunArgs& args) {
#ifdef DFG_HAVE_VIEW
    if (!live_view_) return;
    live_view_->attach(ex);
    view_server_->start();
    std::fprintf(stderr,
                 "view: ws://%s:%u (%zu channels): in Foxglove or Lichtblick, open a connection, "
                 "Foxglove WebSocket, this address; layout in tools/view/\n",
                 args.view_address.c_str(), static_cast<unsigned>(view_server_->port()),
                 live_view_->channels());
    if (!live_view_->not_viewed().empty()) {
      std::string list;
      for (const auto& n : live_view_->not_viewed()) list += (list.empty() ? "" : ", ") + n;
      std::fprintf(stderr, "view: not shown (no view for the type): %s\n", list.c_str());
    }
    if (args.view_wait > 0) {
      std::fprintf(stderr, "view: waiting up to %.0f s for a client\n", args.view_wait);
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(args.view_wait));
      while (view_server_->stats().clients_connected == 0 &&
             std::chrono::steady_clock::now() < until && !interrupted_)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      // The client subscribes after it has read the channels: give it a moment.
      if (view_server_->stats().clients_connected > 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
#else
    (void)ex;
    (void)args;
#endif
  }
  /// The DDS entities; waits for the peers (interrupt() ends the wait).
  void attach_link(Executor& ex) {
#ifdef DFG_HAVE_DDS
    if (exposure_) exposure_->attach(ex);
    if (link_) link_->attach(ex);
#else
    (void)ex;
#endif
  }
  /// From the signal thread: a wait for peers in attach_link() ends.
  void interrupt() {
    interrupted_ = true;
#ifdef DFG_HAVE_DDS
    if (link_) link_->interrupt();
#endif
  }
  /// After the run: the link closed (acknowledgements awaited, every DDS entity deleted), the
  /// recording finished at the run's end time.
  void close(const RunResult& r, const RunArgs& args) {
#ifdef DFG_HAVE_DDS
    if (link_) link_->close();
    if (exposure_) exposure_->close();
#endif
#ifdef DFG_HAVE_VIEW
    if (live_view_) {
      live_view_->close();
      view_server_->stop();
      const auto s = view_server_->stats();
      const auto v = live_view_->stats();
      std::fprintf(stderr,
                   "view: %llu clients; %llu messages sent, %llu dropped for slow clients, %llu "
                   "behind the server, %llu in the view's queue\n",
                   static_cast<unsigned long long>(s.clients_connected),
                   static_cast<unsigned long long>(s.sent),
                   static_cast<unsigned long long>(s.dropped_slow),
                   static_cast<unsigned long long>(s.dropped_pending),
                   static_cast<unsigned long long>(v.dropped));
      if (v.failed)
        std::fprintf(stderr, "view: %llu messages could not be shown (last: %s)\n",
                     static_cast<unsigned long long>(v.failed), v.last_error.c_str());
    }
    if (recorded_view_) {
      recorded_view_->close();
      view_recording_->close();
      const auto v = recorded_view_->stats();
      if (!args.quiet)
        std::fprintf(stderr, "recorded %llu view messages on %zu channels into %s (%.1f MB)\n",
                     static_cast<unsigned long long>(view_recording_->messages()),
                     view_recording_->channel_count(), args.record.c_str(),
                     static_cast<double>(view_recording_->bytes()) / 1e6);
      if (v.failed)
        std::fprintf(stderr, "view recording: %llu messages could not be converted (last: %s)\n",
                     static_cast<unsigned long long>(v.failed), v.last_error.c_str());
    }
#endif
#ifdef DFG_HAVE_RECORD
    if (recording_) {
      recording_->close(r.end_time);
      if (!args.quiet)
        std::fprintf(stderr, "recorded %llu messages on %zu channels into %s (%.1f MB)\n",
                     static_cast<unsigned long long>(recording_->messages()),
                     recording_->topics().size(), args.record.c_str(),
                     static_cast<double>(recording_->bytes()) / 1e6);
    }
#else
    (void)r;
    (void)args;
#endif
  }

 private:
#ifdef DFG_HAVE_DDS
  std::unique_ptr<dds::HostLink> link_;
  std::unique_ptr<dds::Exposure> exposure_;
#endif
#ifdef DFG_HAVE_RECORD
  std::unique_ptr<record::Recording> recording_;
#endif
#ifdef DFG_HAVE_VIEW
  std::unique_ptr<view::ViewServer> view_server_;
  std::unique_ptr<view::GraphView> live_view_;
  std::unique_ptr<view::ViewRecording> view_recording_;
  std::unique_ptr<view::GraphView> recorded_view_;
#endif
  std::atomic<bool> interrupted_{false};
};

/// SIGINT/SIGTERM (and the internal SIGUSR1, "the run is over"), blocked in the calling thread
/// before any other thread exists, so that every thread inherits the mask and only the
/// SignalWatcher receives them.
sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

/// A thread that turns the first SIGINT/SIGTERM into a drain-and-stop of the executor (and an
/// interrupted wait for DDS peers); a second one ends the process at once.
class SignalWatcher {
 public:
  SignalWatcher(sigset_t signals, Executor& ex, RunExtensions& extensions)
      : thread_([signals, &ex, &extensions] {
          int sig = 0;
          int count = 0;
          for (;;) {
            if (sigwait(&signals, &sig) != 0 || sig == SIGUSR1) return;
            if (++count == 1) {
              std::fprintf(stderr,
                           "\n%s: stopping (draining in-flight messages; again to quit at once)\n",
                           sig == SIGINT ? "SIGINT" : "SIGTERM");
              extensions.interrupt();
              ex.request_stop(sig == SIGINT ? "SIGINT" : "SIGTERM");
            } else {
              std::_Exit(130);
            }
          }
        }) {}
  ~SignalWatcher() {
    pthread_kill(thread_.native_handle(), SIGUSR1);
    thread_.join();
  }
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

 private:
  std::thread thread_;
};

/// --metrics FILE, written atomically: the text goes into a temporary file in the same folder,
/// which then replaces FILE (rename), so that FILE is at every instant either absent or a
/// complete JSON document, never a truncated one, whenever the process is killed.
class MetricsFile {
 public:
  /// Tries the folder at once, so that a path that cannot be written is an error before the
  /// run, not after the flight. Throws std::runtime_error naming the path.
  explicit MetricsFile(std::string path)
      : path_(std::move(path)), tmp_(path_ + ".tmp-" + std::to_string(getpid())) {
    std::FILE* f = std::fopen(tmp_.c_str(), "w");
    if (!f)
      throw std::runtime_error("cannot write the metrics to '" + path_ +
                               "': " + std::strerror(errno));
    std::fclose(f);
    std::remove(tmp_.c_str());
  }
  /// Thread-safe. Returns false (and says so) when the file could not be written.
  bool write(const RunResult& r, const std::map<std::string, std::string>& labels) {
    const std::string text = format_metrics_json(r, labels);
    std::lock_guard<std::mutex> lock(mu_);
    // No fsync: the rename is atomic for every reader and against the process being killed;
    // only a crash of the whole machine could leave the new name on unwritten data.
    std::FILE* f = std::fopen(tmp_.c_str(), "w");
    bool ok = f && std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (f && std::fclose(f) != 0) ok = false;
    if (ok && std::rename(tmp_.c_str(), path_.c_str()) != 0) ok = false;
    if (!ok) {
      std::fprintf(stderr, "error: cannot write the metrics to '%s': %s\n", path_.c_str(),
                   std::strerror(errno));
      std::remove(tmp_.c_str());
    }
    return ok;
  }

 private:
  std::string path_, tmp_;
  std::mutex mu_;
};

/// Rewrites the metrics file every `period` seconds while the graph runs (stop_reason
/// "running", end_time_ns 0), so that a host killed without the chance to finish (SIGKILL, the
/// OOM killer, a watchdog of its own) leaves its last figures instead of nothing. Stops at the
/// first failed write (which is reported); the final write after the run comes regardless.
class PeriodicMetrics {
 public:
  PeriodicMetrics(MetricsFile* file, Executor& ex, std::map<std::string, std::string> labels,
                  double period) {
    if (!file || !(period > 0)) return;
    thread_ = std::thread([this, file, &ex, labels = std::move(labels), period] {
      const auto t0 = std::chrono::steady_clock::now();
      const auto step = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(period));
      auto next = t0 + step;
      std::unique_lock<std::mutex> lock(mu_);
      while (!stop_cv_.wait_until(lock, next, [this] { return stop_; })) {
        lock.unlock();
        RunResult r;
        r.stop_reason = "running";
        r.metrics = ex.metrics_now();
        r.wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const bool ok = r.metrics.empty() || file->write(r, labels);
        lock.lock();
        if (!ok) return;
        next += step;
      }
    });
  }
  ~PeriodicMetrics() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    stop_cv_.notify_all();
    thread_.join();
  }
  PeriodicMetrics(const PeriodicMetrics&) = delete;
  PeriodicMetrics& operator=(const PeriodicMetrics&) = delete;

 private:
  std::mutex mu_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
  std::thread thread_;
};

RunOptions run_options(const RunArgs& args, const std::shared_ptr<spdlog::sinks::sink>& sink) {
  RunOptions o;
  if (args.duration > 0) o.duration = args.duration;
  if (!args.clock.empty())
    o.clock = args.clock == "deterministic" ? ClockKind::kDeterministic : ClockKind::kWall;
  o.trace_path = args.trace;
  o.workers = args.workers;
  o.host = args.host;
  o.log_sink = sink;
  return o;
}

void print_summary(const GraphSpec& g, const RunArgs& args, const RunOptions& o,
                   const RunResult& r) {
  std::fprintf(stderr, "\n%s%s%s: %s after %.2f s (%s clock)\n", g.name.c_str(),
               args.host.empty() ? "" : " host ", args.host.c_str(), r.stop_reason.c_str(),
               r.wall_seconds, clock_name(o, g));
  std::fputs(format_metrics(r.metrics).c_str(), stderr);
}

}  // namespace

int cmd_run(const RunArgs& args) {
  tune_process_allocator();
  const sigset_t signals = block_stop_signals();

  // On demand: a host loads the plugins of its own nodes only (Catalog::on_demand), and the
  // loader checks the other hosts' nodes only where their edges cross to this one.
  Catalog catalog = Catalog::on_demand();
  GraphSpec g;
  LoadOptions lo;
  lo.overrides = args.set;
  lo.expose = args.expose;
  lo.host = args.host;
  if (!load_graph_file(args.graph, lo, catalog, g)) return 1;
  std::unique_ptr<MetricsFile> metrics;
  try {
    if (!args.metrics.empty()) metrics = std::make_unique<MetricsFile>(args.metrics);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  // One sink for the executor's and the transport's loggers, so that their lines interleave.
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  sink->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  RunOptions o = run_options(args, sink);
  int status = 0;
  try {
    RunExtensions extensions(args, g, catalog, o, sink);
    Executor ex(g, catalog, o);
    extensions.attach_recording(ex);
    const std::map<std::string, std::string> labels{
        {"graph", g.name}, {"host", args.host}, {"clock", clock_name(o, g)}};
    RunResult r;
    {
      SignalWatcher watcher(signals, ex, extensions);
      PeriodicMetrics periodic(metrics.get(), ex, labels, args.metrics_every);
      extensions.attach_link(ex);
      extensions.attach_view(ex, args);
      r = ex.run();
      extensions.close(r, args);
    }
    if (!args.quiet) print_summary(g, args, o, r);
    if (metrics && !metrics->write(r, labels)) status = 1;
    if (!r.ok) {
      std::fprintf(stderr, "error: %s\n", r.error.c_str());
      status = 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    status = 1;
    if (metrics) {  // the run did not start or end normally: say so, with no nodes
      RunResult failed;
      failed.ok = false;
      failed.error = e.what();
      failed.stop_reason = "error";
      metrics->write(failed, {{"graph", g.name}, {"host", args.host}});
    }
  }
  return status;
}

}  // namespace dfg::cli
