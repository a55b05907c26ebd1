#include "record_commands.hpp"

#include "commands.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"

#ifdef DFG_HAVE_RECORD
#include "dfg/dds/codec.hpp"
#include "dfg/record/cdr.hpp"
#include "dfg/record/mcap.hpp"
#include "dfg/record/record.hpp"
#ifdef DFG_HAVE_VIEW
#include "dfg_view/graph_view.hpp"
#include "dfg_view/view_recording.hpp"
#endif
#endif

namespace dfg::cli {

namespace {

struct Args {
  std::string graph, file, topic, clock, compression = "zstd", speed = "max", host, out, other,
                                         profile = "dfg";
  int jpeg_quality = 75;
  std::vector<std::string> set, edges, replace;
  double duration = 0;
  int count = 0;
  bool loop = false, quiet = false, prefix = false;
};
Args args;
CLI::App *record_cmd = nullptr, *replay_cmd = nullptr, *info_cmd = nullptr, *echo_cmd = nullptr,
         *diff_cmd = nullptr;

std::vector<std::string> split_commas(const std::vector<std::string>& in) {
  std::vector<std::string> out;
  for (const auto& s : in) {
    std::size_t a = 0;
    while (a <= s.size()) {
      std::size_t b = s.find(',', a);
      if (b == std::string::npos) b = s.size();
      if (b > a) out.push_back(s.substr(a, b - a));
      a = b + 1;
    }
  }
  return out;
}

#ifdef DFG_HAVE_RECORD

bool load(const std::string& path, const std::vector<std::string>& set, const Catalog& catalog,
          GraphSpec& g, const std::vector<std::string>& replaced = {}) {
  try {
    LoadOptions lo;
    lo.overrides = set;
    lo.replaced = replaced;
    g = load_graph(path, catalog, lo);
    return true;
  } catch (const GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    return false;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return false;
  }
}

/// Runs `ex` with SIGINT/SIGTERM asking it to drain and stop (a second one quits at once),
/// and `tick` called every 200 ms from another thread until the run ends.
RunResult run_with_signals(Executor& ex, const sigset_t& signals,
                           const std::function<void()>& tick) {
  std::atomic<bool> done{false};
  std::thread watcher([&ex, signals] {
    int sig = 0, count = 0;
    for (;;) {
      if (sigwait(&signals, &sig) != 0 || sig == SIGUSR1) return;
      if (++count == 1) {
        std::fprintf(stderr,
                     "\n%s: stopping (draining in-flight messages; again to quit at once)\n",
                     sig == SIGINT ? "SIGINT" : "SIGTERM");
        ex.request_stop(sig == SIGINT ? "SIGINT" : "SIGTERM");
      } else {
        std::_Exit(130);
      }
    }
  });
  std::thread ticker;
  if (tick)
    ticker = std::thread([&] {
      while (!done) {
        tick();
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  RunResult r;
  try {
    r = ex.run();
  } catch (...) {
    done = true;
    if (ticker.joinable()) ticker.join();
    pthread_kill(watcher.native_handle(), SIGUSR1);
    watcher.join();
    throw;
  }
  done = true;
  if (ticker.joinable()) ticker.join();
  pthread_kill(watcher.native_handle(), SIGUSR1);
  watcher.join();
  return r;
}

sigset_t block_signals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &s, nullptr);
  return s;
}

int report(const GraphSpec& g, const RunResult& r, ClockKind clock) {
  if (!args.quiet) {
    std::fprintf(stderr, "\n%s: %s after %.2f s (%s clock)\n", g.name.c_str(),
                 r.stop_reason.c_str(), r.wall_seconds,
                 clock == ClockKind::kDeterministic ? "deterministic" : "wall");
    std::fputs(format_metrics(r.metrics).c_str(), stderr);
  }
  if (!r.ok) {
    std::fprintf(stderr, "error: %s\n", r.error.c_str());
    return 1;
  }
  return 0;
}

// `dfg record GRAPH FILE` is `dfg run GRAPH --record FILE`, kept because users look for it.
int cmd_record() {
  RunArgs r;
  r.graph = args.graph;
  r.set = args.set;
  r.duration = args.duration;
  r.clock = args.clock;
  r.quiet = args.quiet;
  r.host = args.host;
  r.record = args.file;
  r.record_edges = split_commas(args.edges);
  r.record_compression = args.compression;
  r.record_profile = args.profile;
  r.jpeg_quality = args.jpeg_quality;
  return cmd_run(r);
}

int cmd_replay() {
  tune_process_allocator();
  sigset_t signals = block_signals();
  Catalog catalog = Catalog::from_search_path();
  GraphSpec g;
  // The replaced nodes' inputs, clients and parameters are dropped by the replacement, so the
  // graph is checked as it will run: a placeholder for a replaced node needs nothing wired.
  const std::vector<std::string> replaced = split_commas(args.replace);
  if (!load(args.graph, args.set, catalog, g, replaced)) return 1;
  try {
    record::ReplayOptions ro;
    ro.replace = replaced;
    ro.loop = args.loop;
    if (args.speed != "max") {
      try {
        ro.speed = std::stod(args.speed);
      } catch (...) {
        ro.speed = -1;
      }
      if (!(ro.speed > 0)) {
        std::fprintf(stderr,
                     "error: --speed is 'max' or a factor > 0 (1.0: as recorded), not '%s'\n",
                     args.speed.c_str());
        return 1;
      }
    }
    record::Replay replay(args.file, g, catalog, ro);
    if (replay.reader().truncated())
      std::fprintf(stderr,
                   "warning: %s is truncated (%s): replaying up to its last complete chunk\n",
                   args.file.c_str(), replay.reader().truncation().c_str());
    RunOptions o;
    o.clock = replay.clock();
    if (args.duration > 0) o.duration = args.duration;
    // --record: the replayed run's outputs (and the replayed ones) into a new file, e.g. to
    // compare with the live recording (dfg bag diff).
    std::unique_ptr<record::Recording> recording;
#ifdef DFG_HAVE_VIEW
    // --profile view: the replayed run as Foxglove and Lichtblick show it (a raw recording made
    // into a view recording afterwards).
    std::unique_ptr<view::ViewRecording> view_file;
    std::unique_ptr<view::GraphView> view_taps;
    if (!args.out.empty() && args.profile == "view") {
      record::McapWriterOptions mo;
      mo.compression = args.compression == "none" ? "" : args.compression;
      view_file = std::make_unique<view::ViewRecording>(
          args.out, mo,
          std::map<std::string, std::string>{
              {"clock", *o.clock == ClockKind::kDeterministic ? "deterministic" : "wall"},
              {"graph", g.file},
              {"graph_name", g.name},
              {"profile", "view"},
              {"replayed", args.file}});
      view::GraphViewOptions vo;
      vo.view.jpeg_quality = args.jpeg_quality;
      vo.asynchronous = false;
      vo.metrics_period = 0;
      view_taps = std::make_unique<view::GraphView>(g, catalog, *view_file, vo);
    }
#else
    if (args.profile == "view")
      throw std::runtime_error(
          "--profile view needs libwebsocketpp-dev and libasio-dev, which this dfg was built "
          "without (install them, then rebuild)");
#endif
    if (!args.out.empty() && args.profile != "view") {
      record::RecordOptions rec;
      rec.mcap.compression = args.compression == "none" ? "" : args.compression;
      rec.clock = *o.clock == ClockKind::kDeterministic ? "deterministic" : "wall";
      recording = std::make_unique<record::Recording>(g, catalog, args.out, rec);
    }
    Executor ex(g, catalog, o);
    if (recording) recording->attach(ex);
#ifdef DFG_HAVE_VIEW
    if (view_taps) view_taps->attach(ex);
#endif
    const bool tty = isatty(STDERR_FILENO) && !args.quiet;
    const auto& p = replay.progress();
    auto bar = [&p] {
      const double f =
          p.span > 0
              ? std::min(1.0, static_cast<double>(p.time.load()) / static_cast<double>(p.span))
              : (p.total ? static_cast<double>(p.published.load()) / static_cast<double>(p.total)
                         : 1.0);
      const int w = 40, full = static_cast<int>(f * w);
      std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  %.2f / %.2f s  %" PRIu64 " msgs", full,
                   "========================================", w - full, "", 100 * f,
                   p.time.load() * 1e-9, p.span * 1e-9, p.published.load());
      std::fflush(stderr);
    };
    RunResult r = run_with_signals(ex, signals, tty ? std::function<void()>(bar) : nullptr);
    if (tty) {
      bar();
      std::fputc('\n', stderr);
    }
    if (recording) {
      recording->close(r.end_time);
      if (!args.quiet)
        std::fprintf(stderr, "recorded %" PRIu64 " messages into %s\n", recording->messages(),
                     args.out.c_str());
    }
#ifdef DFG_HAVE_VIEW
    if (view_taps) {
      view_taps->close();
      view_file->close();
      if (!args.quiet)
        std::fprintf(stderr, "recorded %" PRIu64 " view messages into %s\n", view_file->messages(),
                     args.out.c_str());
    }
#endif
    return report(g, r, *o.clock);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

int cmd_info() {
  try {
    record::McapReader r(args.file);
    record::McapStatistics s = r.statistics();
    const double dur = s.message_count ? (s.message_end_time - s.message_start_time) * 1e-9 : 0.0;
    std::printf("file:      %s%s\n", args.file.c_str(), r.truncated() ? "  (truncated)" : "");
    if (r.truncated())
      std::printf("truncated: %s; counts are of the complete chunks\n", r.truncation().c_str());
    std::printf("messages:  %" PRIu64 "\n", s.message_count);
    std::printf("duration:  %.3f s\n", dur);
    if (!r.truncated())
      std::printf("chunks:    %u (indexed: %zu)\n", s.chunk_count, r.chunk_index_count());
    auto meta = r.metadata().find("dfg");
    if (meta != r.metadata().end())
      for (const auto& [k, v] : meta->second)
        std::printf("%-10s %s\n", (k + ":").c_str(), v.c_str());
    std::printf("channels:\n");
    for (const auto& [id, c] : r.channels()) {
      const auto it = s.channel_message_counts.find(id);
      const std::uint64_t n = it == s.channel_message_counts.end() ? 0 : it->second;
      const auto sc = r.schemas().find(c.schema_id);
      std::printf("  %-28s %-24s %8" PRIu64 " msgs  %8.2f Hz\n", c.topic.c_str(),
                  sc == r.schemas().end() ? "?" : sc->second.name.c_str(), n,
                  dur > 0 ? (n > 1 ? (n - 1) / dur : 0) : 0.0);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

int cmd_echo() {
  try {
    record::McapReader r(args.file);
    const record::McapChannel* ch = r.find_channel(args.topic);
    if (!ch) {
      std::fprintf(stderr, "error: %s has no channel '%s'; it has:", args.file.c_str(),
                   args.topic.c_str());
      for (const auto& [id, c] : r.channels()) std::fprintf(stderr, " %s", c.topic.c_str());
      std::fprintf(stderr, "\n");
      return 1;
    }
    auto t = ch->metadata.find("dfg_type");
    const dds::Codec* codec = t != ch->metadata.end() ? dds::find_codec(t->second) : nullptr;
    if (!codec && r.schemas().count(ch->schema_id))
      codec = dds::find_codec_by_wire_type(r.schemas().at(ch->schema_id).name);
    if (!codec) {
      std::fprintf(stderr, "error: channel '%s' has a type this dfg cannot decode\n",
                   args.topic.c_str());
      return 1;
    }
    record::McapCursor cur = r.messages();
    record::McapMessage m;
    int n = 0;
    while (cur.next(m)) {
      if (m.channel != ch->id) continue;
      try {
        MessagePtr msg = record::from_cdr(*codec, m.data, m.size);
        std::printf("[%.6f] %s\n", m.log_time * 1e-9, codec->describe(*msg).c_str());
      } catch (const dds::DecodeError& e) {
        std::printf("[%.6f] undecodable (%s): %s\n", m.log_time * 1e-9, e.reason().c_str(),
                    e.what());
      }
      if (args.count > 0 && ++n >= args.count) break;
    }
    if (r.truncated())
      std::fprintf(stderr, "note: the file is truncated (%s)\n", r.truncation().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

// Compares two recordings channel by channel: the sequence of (stamp, serialized message) of
// each topic, ignoring when the messages were logged (a replay at max speed logs them at other
// times than the live run). For "did my change, or the replay, alter any output?".
int cmd_diff() {
  struct Msg {
    std::uint64_t stamp;
    std::vector<std::uint8_t> data;
  };
  struct Side {
    std::map<std::string, std::vector<Msg>> topics;
    std::map<std::string, const dds::Codec*> codecs;
  };
  try {
    const std::vector<std::string> only = split_commas(args.edges);
    auto read = [&only](const std::string& path, Side& side) {
      record::McapReader r(path);
      if (r.truncated())
        std::fprintf(stderr, "note: %s is truncated (%s)\n", path.c_str(), r.truncation().c_str());
      std::map<std::uint16_t, std::string> names;
      for (const auto& [id, c] : r.channels()) {
        if (!only.empty() && std::find(only.begin(), only.end(), c.topic) == only.end()) continue;
        names[id] = c.topic;
        side.topics[c.topic];
        auto t = c.metadata.find("dfg_type");
        side.codecs[c.topic] = t != c.metadata.end() ? dds::find_codec(t->second) : nullptr;
      }
      record::McapCursor cur = r.messages();
      record::McapMessage m;
      while (cur.next(m)) {
        auto it = names.find(m.channel);
        if (it != names.end())
          side.topics[it->second].push_back(
              {m.publish_time, std::vector<std::uint8_t>(m.data, m.data + m.size)});
      }
    };
    Side a, b;
    read(args.file, a);
    read(args.other, b);
    for (const auto& t : only)
      if (!a.topics.count(t) && !b.topics.count(t)) {
        std::fprintf(stderr, "error: neither file has a channel '%s'\n", t.c_str());
        return 2;
      }
    int differing = 0, compared = 0;
    auto show = [](const Side& s, const std::string& topic, const Msg& m) {
      const dds::Codec* c = s.codecs.at(topic);
      if (!c) return std::string("(no codec)");
      try {
        std::string d = c->describe(*record::from_cdr(*c, m.data.data(), m.data.size()));
        return d.size() > 160 ? d.substr(0, 160) + "..." : d;
      } catch (const std::exception& e) {
        return std::string("(undecodable: ") + e.what() + ")";
      }
    };
    std::set<std::string> all;
    for (const auto& [t, v] : a.topics) all.insert(t);
    for (const auto& [t, v] : b.topics) all.insert(t);
    for (const auto& t : all) {
      if (!a.topics.count(t) || !b.topics.count(t)) {
        std::printf("  %-30s only in %s\n", t.c_str(),
                    a.topics.count(t) ? args.file.c_str() : args.other.c_str());
        if (!only.empty()) ++differing;
        continue;
      }
      ++compared;
      const auto& va = a.topics.at(t);
      const auto& vb = b.topics.at(t);
      std::size_t same = 0, first = std::min(va.size(), vb.size());
      for (std::size_t i = 0; i < std::min(va.size(), vb.size()); ++i) {
        if (va[i].stamp == vb[i].stamp && va[i].data == vb[i].data) {
          ++same;
        } else if (first == std::min(va.size(), vb.size())) {
          first = i;
        }
      }
      const std::size_t common = std::min(va.size(), vb.size());
      // --prefix: recordings that stopped at different moments (two hosts of a split run)
      // agree when the shorter one is a prefix of the longer one.
      const bool equal = same == common && (va.size() == vb.size() || (args.prefix && common > 0));
      std::printf("  %-30s %s  %zu vs %zu msgs, %zu identical\n", t.c_str(),
                  !equal                   ? "DIFFERS"
                  : va.size() == vb.size() ? "same   "
                                           : "prefix ",
                  va.size(), vb.size(), same);
      if (!equal) {
        ++differing;
        if (first < std::min(va.size(), vb.size())) {
          std::printf(
              "      first difference at message %zu:\n      < [%.6f] %s\n      > [%.6f] %s\n",
              first, va[first].stamp * 1e-9, show(a, t, va[first]).c_str(), vb[first].stamp * 1e-9,
              show(b, t, vb[first]).c_str());
        }
      }
    }
    std::printf("%d of %d compared channels differ\n", differing, compared);
    return differing ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

#endif  // DFG_HAVE_RECORD

}  // namespace

void register_record_commands(CLI::App& app) {
  record_cmd = app.add_subcommand("record", "run a graph and record its outputs into an MCAP file");
  record_cmd->add_option("graph", args.graph, "graph file")->required();
  record_cmd->add_option("file", args.file, "MCAP file to write")->required();
  record_cmd->add_option("--edges", args.edges,
                         "outputs to record: node/port,... (default: every output)");
  record_cmd->add_option("--set", args.set, "override a parameter: node.param=value (repeatable)");
  record_cmd->add_option("--duration", args.duration, "seconds to run");
  record_cmd->add_option("--clock", args.clock, "wall or deterministic (default: the graph file's)")
      ->check(CLI::IsMember({"wall", "deterministic"}));
  record_cmd->add_option("--compression", args.compression, "zstd (default) or none")
      ->check(CLI::IsMember({"zstd", "none"}));
  record_cmd->add_option("--host", args.host,
                         "run and record only this host's nodes (as dfg run --host)");
  record_cmd->add_flag("--quiet", args.quiet, "no metrics table at exit");
  record_cmd->add_option("--profile", args.profile, "dfg (default) or view (as dfg run --profile)")
      ->check(CLI::IsMember({"dfg", "view"}));
  record_cmd->add_option("--jpeg-quality", args.jpeg_quality, "with --profile view (default 75)")
      ->check(CLI::Range(1, 100));

  replay_cmd =
      app.add_subcommand("replay", "feed a recording into a graph in place of some of its nodes");
  replay_cmd->add_option("file", args.file, "MCAP file")->required();
  replay_cmd->add_option("graph", args.graph, "graph file")->required();
  replay_cmd
      ->add_option("--replace", args.replace, "nodes whose recorded outputs are replayed: id,...")
      ->required();
  replay_cmd->add_option("--speed", args.speed,
                         "max (deterministic clock, default) or a factor of the recorded pace");
  replay_cmd->add_flag("--loop", args.loop, "start over at the end");
  replay_cmd->add_option("--set", args.set, "override a parameter: node.param=value (repeatable)");
  replay_cmd->add_option("--duration", args.duration, "seconds to run");
  replay_cmd->add_option("--record", args.out,
                         "record the replayed run's outputs into this MCAP file");
  replay_cmd->add_option("--compression", args.compression, "with --record: zstd (default) or none")
      ->check(CLI::IsMember({"zstd", "none"}));
  replay_cmd->add_flag("--quiet", args.quiet, "no progress bar or metrics table");
  replay_cmd
      ->add_option("--profile", args.profile,
                   "with --record: dfg (default) or view (ROS 2 types that Foxglove and "
                   "Lichtblick display: a raw recording made into a view recording)")
      ->check(CLI::IsMember({"dfg", "view"}));
  replay_cmd->add_option("--jpeg-quality", args.jpeg_quality, "with --profile view (default 75)")
      ->check(CLI::Range(1, 100));

  auto* bag = app.add_subcommand("bag", "look into MCAP recordings");
  bag->require_subcommand(1);
  info_cmd = bag->add_subcommand("info", "channels, types, message counts, duration and rates");
  info_cmd->add_option("file", args.file, "MCAP file")->required();
  echo_cmd = bag->add_subcommand("echo", "print the messages of one channel");
  echo_cmd->add_option("file", args.file, "MCAP file")->required();
  echo_cmd->add_option("topic", args.topic, "channel topic, e.g. counter/out")->required();
  echo_cmd->add_option("--count", args.count, "stop after this many messages");
  diff_cmd = bag->add_subcommand(
      "diff",
      "compare two recordings channel by channel (stamps and contents); exit 1 if they differ");
  diff_cmd->add_option("file", args.file, "first MCAP file")->required();
  diff_cmd->add_option("other", args.other, "second MCAP file")->required();
  diff_cmd->add_option("--topics", args.edges,
                       "only these channels: node/port,... (default: every channel in both)");
  diff_cmd->add_flag("--prefix", args.prefix,
                     "a channel also agrees when the shorter recording is a prefix of the longer");
}

int run_record_commands() {
  const bool any = (record_cmd && *record_cmd) || (replay_cmd && *replay_cmd) ||
                   (info_cmd && *info_cmd) || (echo_cmd && *echo_cmd) || (diff_cmd && *diff_cmd);
  if (!any) return -1;
#ifdef DFG_HAVE_RECORD
  if (*record_cmd) return cmd_record();
  if (*replay_cmd) return cmd_replay();
  if (*info_cmd) return cmd_info();
  if (*diff_cmd) return cmd_diff();
  return cmd_echo();
#else
  std::fprintf(
      stderr,
      "error: this dfg was built without MCAP recording (needs cyclonedds-dev and libzstd-dev)\n");
  return 1;
#endif
}

}  // namespace dfg::cli
